#pragma once
// A map table (map_table.hpp) as one GeoTIFF: every column a float32 band (band names and
// units in GDAL's metadata tag, so gdalinfo and QGIS show them), north up, NaN as nodata
// (GDAL_NODATA) for unknown cells. Georeferencing: ModelTiepoint maps the raster's
// top-left corner (pixel-is-area) to the map frame's (x_min, y_max) and ModelPixelScale
// is the cell size, in metres. The CRS (docs/export.md):
//  * the map file has the map frame's geodetic origin (map_file.hpp, version 2, filled when
//    the maps were built from an INS's geodetic poses): a projected CRS, transverse
//    Mercator on WGS 84 with its natural origin at the map origin's latitude and longitude,
//    no false easting or northing, and the scale at the origin (R + h) / R for the
//    origin's height h (R the Gaussian mean radius there), so the map frame's (x, y) are
//    its (easting, northing): the map frame measures metres at the origin's height, the
//    projection on the ellipsoid. They agree to well under a millimetre within a few
//    hundred metres of the origin (the remaining terms grow as distance³/R² and as
//    h · distance · e'²/R);
//  * otherwise a user-defined local engineering system in metres (GTModelTypeGeoKey =
//    user-defined, named in GTCitationGeoKey), which GDAL reads as LOCAL_CS.
//
// The file is built in memory (at most 2^24 cells × 5 bands × 4 bytes, deflate-compressed)
// and handed to the sink whole, so a failure leaves the caller nothing to clean but its
// own sink. Allocates; not for real-time paths; not thread-safe (libtiff's tag extender is
// process-wide and set once).
#include <string>

#include "core/common/byte_io.hpp"
#include "core/terrain/map_file.hpp"
#include "tools/export/map_table.hpp"

namespace terrastat::exporter {

// Empty on success, else the reason (libtiff's, or the sink's write failure).
std::string write_geotiff(const MapTable& table, ByteSink& sink,
                          const MapGeodeticOrigin& geodetic = {});

}  // namespace terrastat::exporter
