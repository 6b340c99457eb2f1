#pragma once
// A map table (map_table.hpp) as one GeoTIFF: every column a float32 band (band names and
// units in GDAL's metadata tag, so gdalinfo and QGIS show them), north up, NaN as nodata
// (GDAL_NODATA) for unknown cells. Georeferencing: ModelTiepoint maps the raster's
// top-left corner (pixel-is-area) to the map frame's (x_min, y_max) and ModelPixelScale
// is the cell size, in metres. The map files carry no geodetic origin (docs/frames.md: the
// map frame is local ENU about the first accepted INS fix), so the CRS is a user-defined
// local engineering system in metres (GTModelTypeGeoKey = user-defined, named in
// GTCitationGeoKey), which GDAL reads as LOCAL_CS; docs/export.md.
//
// The file is built in memory (at most 2^24 cells × 5 bands × 4 bytes, deflate-compressed)
// and handed to the sink whole, so a failure leaves the caller nothing to clean but its
// own sink. Allocates; not for real-time paths; not thread-safe (libtiff's tag extender is
// process-wide and set once).
#include <string>

#include "core/common/byte_io.hpp"
#include "tools/export/map_table.hpp"

namespace terrastat::exporter {

// Empty on success, else the reason (libtiff's, or the sink's write failure).
std::string write_geotiff(const MapTable& table, ByteSink& sink);

}  // namespace terrastat::exporter
