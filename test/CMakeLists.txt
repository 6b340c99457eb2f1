# Tests: Catch2 2.13. One executable per area; each area folder registers its own with
# terrastat_add_test(). Tests that need ../shared/data carry the ctest label `data` and exit
# with 77 (reported as skipped) when the folder is absent; .ci/run makes absence a failure.
add_library(terrastat_catch_main STATIC support/catch_main.cpp)
target_link_libraries(terrastat_catch_main PUBLIC Catch2::Catch2)
add_library(terrastat_catch_main_data STATIC support/catch_main_data.cpp support/shared_data.cpp)
terrastat_target(terrastat_catch_main_data)
target_link_libraries(terrastat_catch_main_data PUBLIC Catch2::Catch2)

add_library(terrastat_test_support STATIC support/shared_data.cpp support/child_process.cpp)
terrastat_target(terrastat_test_support)
target_link_libraries(terrastat_test_support PUBLIC Catch2::Catch2)

set(TERRASTAT_DATA_SKIP_CODE 77)

# terrastat_add_test(<name> SOURCES ... [LIBS ...] [LABELS ...] [DATA] [TIMEOUT s])
function(terrastat_add_test name)
  cmake_parse_arguments(T "DATA" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  # The allocation counter is compiled into every test so its operator new always wins.
  add_executable(${name} ${T_SOURCES} ${PROJECT_SOURCE_DIR}/test/support/alloc_counter.cpp)
  terrastat_target(${name})
  if(T_DATA)
    target_link_libraries(${name} PRIVATE terrastat_catch_main_data)
    list(APPEND T_LABELS data)
  else()
    target_link_libraries(${name} PRIVATE terrastat_catch_main)
  endif()
  target_link_libraries(${name} PRIVATE terrastat_test_support ${T_LIBS})
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES
    LABELS "${T_LABELS}"
    TIMEOUT ${T_TIMEOUT}
    SKIP_RETURN_CODE ${TERRASTAT_DATA_SKIP_CODE}
    ENVIRONMENT "TERRASTAT_SHARED_DATA=${TERRASTAT_SHARED_DATA};OPENBLAS_NUM_THREADS=1")
endfunction()

# TERRASTAT_TEST_AREAS: a ;-list of test folders to configure (empty: all), so a developer
# can build one area's tests while another area is mid-change.
set(TERRASTAT_TEST_AREAS "" CACHE STRING "Test folders to build (empty = all)")
file(GLOB TERRASTAT_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS TERRASTAT_TEST_DIRS)
  get_filename_component(area ${dir} NAME)
  if(TERRASTAT_TEST_AREAS AND NOT area IN_LIST TERRASTAT_TEST_AREAS)
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
