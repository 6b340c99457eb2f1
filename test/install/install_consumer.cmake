# Run by the install_package test (CMakeLists.txt beside this file) with -P.
# Inputs: BUILD_DIR SCRATCH CONSUMER GENERATOR CXX CXX_FLAGS LINKER_FLAGS BUILD_TYPE
#         TOOLCHAIN EMULATOR (the last two empty unless cross-compiling).
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_package: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "install_package: ${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

string(REPLACE "|" ";" EMULATOR "${EMULATOR}")
file(REMOVE_RECURSE ${SCRATCH})
set(prefix ${SCRATCH}/prefix)
step("install core" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix}
     --component terrastat_dev)

# The installed tree holds core's and the HAL's headers only.
foreach(h core/terrain/terrain_map.hpp core/trav/grid/trav_grid.hpp core/common/byte_io.hpp
        core/cancost/cost_encoder.hpp hal/storage/atomic_file.hpp hal/velodyne/decoder.hpp)
  if(NOT EXISTS ${prefix}/include/terrastat/${h})
    message(FATAL_ERROR "install_package: ${h} not installed")
  endif()
endforeach()
foreach(d sched pipeline config firmware tools test core/cancost/rx)
  if(EXISTS ${prefix}/include/terrastat/${d})
    message(FATAL_ERROR "install_package: ${d} headers installed, only core and hal belong")
  endif()
endforeach()

set(common -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}" -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
if(TOOLCHAIN)
  list(APPEND common -DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN})
endif()

# Negative control: without the prefix, find_package(terrastat) must fail.
file(MAKE_DIRECTORY ${SCRATCH}/empty)
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER} -B ${SCRATCH}/control ${common}
                        -DCMAKE_PREFIX_PATH=${SCRATCH}/empty -Dterrastat_DIR=terrastat_DIR-NOTFOUND
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0)
  message(FATAL_ERROR "install_package: the consumer configured without the installed "
                      "package: the test would not prove the package works")
endif()

step("configure consumer" ${CMAKE_COMMAND} -S ${CONSUMER} -B ${SCRATCH}/consumer ${common}
     -DCMAKE_PREFIX_PATH=${prefix})
step("build consumer" ${CMAKE_COMMAND} --build ${SCRATCH}/consumer)
step("run consumer" ${EMULATOR} ${SCRATCH}/consumer/terrastat_consumer ${SCRATCH}/map.tstat)
message(STATUS "${step_output}")

# pkg-config: the same program from the .pc file's flags alone (native builds; a cross
# pkg-config would need the target's .pc search path, which the toolchain sets for CMake).
if(NOT TOOLCHAIN)
  set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
  foreach(d ${prefix}/lib/*/pkgconfig)
    set(ENV{PKG_CONFIG_PATH} "$ENV{PKG_CONFIG_PATH}:${d}")
  endforeach()
  step("pkg-config" pkg-config --cflags --libs terrastat-hal)
  string(STRIP "${step_output}" pc_flags)
  separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
  separate_arguments(cxx_flags UNIX_COMMAND "${CXX_FLAGS} ${LINKER_FLAGS}")
  step("build via pkg-config" ${CXX} ${cxx_flags} ${CONSUMER}/main.cpp ${pc_flags}
       -o ${SCRATCH}/consumer_pc)
  step("run pkg-config build" ${SCRATCH}/consumer_pc ${SCRATCH}/map_pc.tstat)
endif()
