cmake_minimum_required(VERSION 3.25)
project(terrastat VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TERRASTAT_WERROR "Treat warnings as errors" ON)
option(TERRASTAT_BUILD_TESTS "Build the Catch2 tests" ON)
option(TERRASTAT_BUILD_BENCH "Build the benchmark binaries" ON)
option(TERRASTAT_FUZZ "Build the libFuzzer targets (clang; see the fuzz preset)" OFF)
set(TERRASTAT_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data"
    CACHE PATH "Real captures used by the tests labelled 'data' (skipped when absent)")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/toolchains/cmake")
include(TerrastatWarnings)
include(TerrastatCpuLevel)
include(TerrastatDependencies)

# Layers, lowest first; each may depend only on the ones listed before it (enforced by the
# include path: toolchains/cmake/TerrastatWarnings.cmake). config reads every layer's
# parameter structs, so it sits above the pipeline it configures.
add_subdirectory(core)
add_subdirectory(sched)
add_subdirectory(hal)
add_subdirectory(pipeline)
add_subdirectory(config)
add_subdirectory(firmware)
add_subdirectory(tools)
# cmake --install: the core library, its headers, the CMake package and pkg-config file.
include(TerrastatInstall)
if(TERRASTAT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
