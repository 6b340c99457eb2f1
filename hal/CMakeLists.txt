# hal: one library per device family (velodyne, ins, can, gpio, serial, storage, ...),
# each in its own folder with its own CMakeLists.txt defining terrastat_hal_<folder>. HAL depends on core's types at most.
file(GLOB TERRASTAT_HAL_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS TERRASTAT_HAL_DIRS)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
    get_filename_component(name ${dir} NAME)
    if(TARGET terrastat_hal_${name})
      list(APPEND TERRASTAT_HAL_LIBS terrastat_hal_${name})
    endif()
  endif()
endforeach()
# Every HAL library, for the tools and the firmware that wire them together.
add_library(terrastat_hal INTERFACE)
target_link_libraries(terrastat_hal INTERFACE ${TERRASTAT_HAL_LIBS})
