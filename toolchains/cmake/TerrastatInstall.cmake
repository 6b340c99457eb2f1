# `cmake --install` of the library users can link (docs/library.md): terrastat_core (the
# OS-free statistics: weights, cell moments, terrain and traversability maps, map files) as
# the static library libterrastat_core.a with its headers under include/terrastat/core/,
# an exported CMake package (find_package(terrastat) -> terrastat::core) and a pkg-config
# file (terrastat.pc). Component `terrastat_dev`, so
#   cmake --install build/release --prefix PREFIX --component terrastat_dev
# installs exactly this, whatever else the tree has built.
#
# Headers keep their in-tree paths below the include root ("core/terrain/terrain_map.hpp"),
# so the installed tree has the same one-layer include root as the build's
# layers/core/ link (toolchains/cmake/TerrastatWarnings.cmake): a consumer of terrastat::core
# sees core's headers and nothing else of ours.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TERRASTAT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/terrastat)
set(TERRASTAT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/terrastat)

set_target_properties(terrastat_core PROPERTIES EXPORT_NAME core)
target_include_directories(terrastat_core INTERFACE
                           $<INSTALL_INTERFACE:${TERRASTAT_INSTALL_INCLUDEDIR}>)
install(TARGETS terrastat_core EXPORT terrastatTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT terrastat_dev)
# core/cancost is its own set of targets (the CAN cost path), not part of the package.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/ DESTINATION ${TERRASTAT_INSTALL_INCLUDEDIR}/core
        COMPONENT terrastat_dev
        FILES_MATCHING PATTERN "*.hpp"
        PATTERN "cancost" EXCLUDE)
install(EXPORT terrastatTargets NAMESPACE terrastat:: DESTINATION ${TERRASTAT_INSTALL_CMAKEDIR}
        COMPONENT terrastat_dev)

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/terrastatConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/package/terrastatConfig.cmake
                              INSTALL_DESTINATION ${TERRASTAT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/terrastatConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/terrastatConfig.cmake
              ${CMAKE_BINARY_DIR}/package/terrastatConfigVersion.cmake
        DESTINATION ${TERRASTAT_INSTALL_CMAKEDIR} COMPONENT terrastat_dev)

# pkg-config: the static archive needs LAPACKE and OpenBLAS at link time (rollover's plane
# fit), so they are Requires, not Requires.private.
# Relocatable: the prefix is found from the .pc file's own folder (pkg-config's pcfiledir),
# so `cmake --install --prefix ANY` needs no reconfigure.
file(RELATIVE_PATH TERRASTAT_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" TERRASTAT_PC_TO_PREFIX "${TERRASTAT_PC_TO_PREFIX}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/terrastat.pc.in ${CMAKE_BINARY_DIR}/package/terrastat.pc
               @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/package/terrastat.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT terrastat_dev)
