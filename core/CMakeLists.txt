# core: the statistics. OS-free: no sockets, files, threads or clocks; depends on Eigen and
# LAPACKE and on nothing else of ours. Sources are globbed so that each area (common,
# terrain, trav, ...) can grow without everyone editing one list.
file(GLOB_RECURSE TERRASTAT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# cancost/ builds its own targets (the receiver must not pull in the rest of core).
list(FILTER TERRASTAT_CORE_SOURCES EXCLUDE REGEX "/cancost/")
add_library(terrastat_core STATIC ${TERRASTAT_CORE_SOURCES})
terrastat_target(terrastat_core)
target_link_libraries(terrastat_core PUBLIC Eigen3::Eigen PkgConfig::LAPACKE PkgConfig::OPENBLAS)
add_subdirectory(cancost)
# The traversability kernels vectorise only when the compiler may assume that nothing reads
# floating-point exception flags or libm's errno; nothing in them does, and neither option
# changes a result. Scoped to these files (GCC documents #pragma optimize as a debug aid).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/trav/step/step_batch.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/trav/step/step_chunk.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno")
