# `cmake --install` of the libraries users can link (docs/library.md), component
# `terrastat_dev`:
#   terrastat::core    the OS-free statistics (weights, cell moments, terrain and
#                      traversability maps, map files): libterrastat_core.a
#   terrastat::hal_*   one per device family (storage, serial, velodyne, ins, can, gpio,
#                      replay, ...) and terrastat::cancost (the CAN cost encoding hal_can uses)
#   terrastat::hal     all of the HAL
# with their headers under include/terrastat/{core,hal}/, an exported CMake package
# (find_package(terrastat)) and pkg-config files (terrastat.pc: core; terrastat-hal.pc: the
# HAL on top). So
#   cmake --install build/release --prefix PREFIX --component terrastat_dev
# installs exactly this, whatever else the tree has built.
#
# Headers keep their in-tree paths below the include root ("core/terrain/terrain_map.hpp"),
# as in the build's layer roots (toolchains/cmake/TerrastatWarnings.cmake). The installed
# tree has one root for core and hal: a program sees the HAL's headers, but links only
# what it names.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TERRASTAT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/terrastat)
set(TERRASTAT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/terrastat)

# The HAL's libraries, as hal/CMakeLists.txt gathered them into terrastat_hal.
get_target_property(TERRASTAT_HAL_MEMBERS terrastat_hal INTERFACE_LINK_LIBRARIES)
set(TERRASTAT_INSTALLED_LIBS terrastat_core terrastat_cancost ${TERRASTAT_HAL_MEMBERS})
foreach(lib IN LISTS TERRASTAT_INSTALLED_LIBS)
  string(REGEX REPLACE "^terrastat_" "" export_name ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${export_name})
  target_include_directories(${lib} INTERFACE $<INSTALL_INTERFACE:${TERRASTAT_INSTALL_INCLUDEDIR}>)
endforeach()
set_target_properties(terrastat_hal PROPERTIES EXPORT_NAME hal)
install(TARGETS ${TERRASTAT_INSTALLED_LIBS} terrastat_hal EXPORT terrastatTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT terrastat_dev)
# core/cancost/rx is the freestanding receiver (its own target and include rules), not part
# of the package.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/ DESTINATION ${TERRASTAT_INSTALL_INCLUDEDIR}/core
        COMPONENT terrastat_dev
        FILES_MATCHING PATTERN "*.hpp"
        PATTERN "rx" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/hal/ DESTINATION ${TERRASTAT_INSTALL_INCLUDEDIR}/hal
        COMPONENT terrastat_dev
        FILES_MATCHING PATTERN "*.hpp")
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
# The HAL's archives, each before the ones it uses (a static link resolves left to right):
# the reverse of the order hal/CMakeLists.txt added them is not that order, so it is
# spelled out; a HAL library not named here is appended last.
set(TERRASTAT_HAL_LINK_ORDER terrastat_hal_replay terrastat_hal_velodyne terrastat_hal_ins
    terrastat_hal_can terrastat_hal_gpio terrastat_hal_serial terrastat_hal_storage)
set(TERRASTAT_HAL_PC_LIBS "")
foreach(lib IN LISTS TERRASTAT_HAL_LINK_ORDER TERRASTAT_HAL_MEMBERS)
  if(lib IN_LIST TERRASTAT_HAL_MEMBERS AND NOT TERRASTAT_HAL_PC_LIBS MATCHES "-l${lib}( |$)")
    string(APPEND TERRASTAT_HAL_PC_LIBS " -l${lib}")
  endif()
endforeach()
configure_file(${CMAKE_CURRENT_LIST_DIR}/terrastat-hal.pc.in
               ${CMAKE_BINARY_DIR}/package/terrastat-hal.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/package/terrastat.pc ${CMAKE_BINARY_DIR}/package/terrastat-hal.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT terrastat_dev)
