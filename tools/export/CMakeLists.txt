# Map exports (docs/export.md): a map file as CSV, PCD, PLY and GeoTIFF. The GeoTIFF writer
# needs libgeotiff and libtiff (Debian: libgeotiff-dev, libtiff-dev); where they are absent
# (e.g. a cross build without the arm64 packages) the library is built without it and
# `terrastat export --format tif` says so (exit 1).
add_library(terrastat_export STATIC map_table.cpp point_export.cpp)
terrastat_target(terrastat_export)
target_link_libraries(terrastat_export PUBLIC terrastat_core)

option(TERRASTAT_GEOTIFF "Build the GeoTIFF export when libgeotiff and libtiff are found" ON)
if(TERRASTAT_GEOTIFF)
  find_path(TERRASTAT_GEOTIFF_INCLUDE_DIR geotiff/geotiff.h)
  find_library(TERRASTAT_GEOTIFF_LIBRARY geotiff)
  pkg_check_modules(LIBTIFF IMPORTED_TARGET libtiff-4)
endif()
if(TERRASTAT_GEOTIFF AND TERRASTAT_GEOTIFF_INCLUDE_DIR AND TERRASTAT_GEOTIFF_LIBRARY
   AND LIBTIFF_FOUND)
  set(TERRASTAT_HAVE_GEOTIFF ON CACHE INTERNAL "GeoTIFF export built")
  target_sources(terrastat_export PRIVATE geotiff_export.cpp)
  target_include_directories(terrastat_export SYSTEM PRIVATE ${TERRASTAT_GEOTIFF_INCLUDE_DIR})
  target_link_libraries(terrastat_export PRIVATE ${TERRASTAT_GEOTIFF_LIBRARY} PkgConfig::LIBTIFF)
  target_compile_definitions(terrastat_export PUBLIC TERRASTAT_HAVE_GEOTIFF=1)
else()
  set(TERRASTAT_HAVE_GEOTIFF OFF CACHE INTERNAL "GeoTIFF export built")
  message(STATUS "terrastat export: GeoTIFF disabled (TERRASTAT_GEOTIFF=${TERRASTAT_GEOTIFF}; "
                 "needs libgeotiff-dev and libtiff-dev)")
  target_compile_definitions(terrastat_export PUBLIC TERRASTAT_HAVE_GEOTIFF=0)
endif()
