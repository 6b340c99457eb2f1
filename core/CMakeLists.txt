# core: the statistics. OS-free: no sockets, files, threads or clocks; depends on Eigen and
# LAPACKE and on nothing else of ours. Sources are globbed so that each area (common,
# terrain, trav, ...) can grow without everyone editing one list.
file(GLOB_RECURSE TERRASTAT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(terrastat_core STATIC ${TERRASTAT_CORE_SOURCES})
terrastat_target(terrastat_core)
target_link_libraries(terrastat_core PUBLIC Eigen3::Eigen PkgConfig::LAPACKE PkgConfig::OPENBLAS)
