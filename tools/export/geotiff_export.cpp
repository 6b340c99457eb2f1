#include "tools/export/geotiff_export.hpp"

#include <geotiff/geo_normalize.h>
#include <geotiff/geotiff.h>
#include <geotiff/geovalues.h>
#include <geotiff/xtiffio.h>
#include <tiffio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <span>
#include <vector>

namespace terrastat::exporter {

namespace {

// The TIFF file being built, for libtiff's client I/O procedures.
struct MemoryFile {
  std::vector<unsigned char> bytes;
  std::size_t pos = 0;
};

MemoryFile& file_of(thandle_t h) { return *static_cast<MemoryFile*>(h); }

tmsize_t mem_read(thandle_t h, void* buf, tmsize_t n) {
  MemoryFile& f = file_of(h);
  const std::size_t want = static_cast<std::size_t>(n);
  const std::size_t have = f.pos < f.bytes.size() ? f.bytes.size() - f.pos : 0;
  const std::size_t k = std::min(want, have);
  if (k > 0) {
    std::memcpy(buf, f.bytes.data() + f.pos, k);
    f.pos += k;
  }
  return static_cast<tmsize_t>(k);
}

tmsize_t mem_write(thandle_t h, void* buf, tmsize_t n) {
  MemoryFile& f = file_of(h);
  const auto k = static_cast<std::size_t>(n);
  if (f.pos + k > f.bytes.size()) {
    // No exception may unwind through libtiff's C frames: out of memory is a failed write.
    try {
      f.bytes.resize(f.pos + k);
    } catch (...) {
      return 0;
    }
  }
  std::memcpy(f.bytes.data() + f.pos, buf, k);
  f.pos += k;
  return n;
}

toff_t mem_seek(thandle_t h, toff_t off, int whence) {
  MemoryFile& f = file_of(h);
  const auto o = static_cast<std::size_t>(off);
  switch (whence) {
    case SEEK_SET:
      f.pos = o;
      break;
    case SEEK_CUR:
      f.pos += o;
      break;
    default:
      f.pos = f.bytes.size() + o;
      break;
  }
  return static_cast<toff_t>(f.pos);
}

int mem_close(thandle_t /*h*/) { return 0; }
toff_t mem_size(thandle_t h) { return static_cast<toff_t>(file_of(h).bytes.size()); }
int mem_map(thandle_t /*h*/, void** /*base*/, toff_t* /*size*/) { return 0; }
void mem_unmap(thandle_t /*h*/, void* /*base*/, toff_t /*size*/) {}

// GDAL's private tags (nodata, band metadata), registered with libtiff once, after
// libgeotiff's own extender (XTIFFInitialize), which it then chains to.
TIFFExtendProc g_parent_extender = nullptr;

void add_gdal_tags(TIFF* tif) {
  static std::array<char, 13> metadata_name{"GDALMetadata"};
  static std::array<char, 16> nodata_name{"GDALNoDataValue"};
  static const std::array<TIFFFieldInfo, 2> info{{
      {TIFFTAG_GDAL_METADATA, -1, -1, TIFF_ASCII, FIELD_CUSTOM, 1, 0, metadata_name.data()},
      {TIFFTAG_GDAL_NODATA, -1, -1, TIFF_ASCII, FIELD_CUSTOM, 1, 0, nodata_name.data()},
  }};
  if (TIFFFindField(tif, TIFFTAG_GDAL_NODATA, TIFF_ANY) == nullptr) {
    TIFFMergeFieldInfo(tif, info.data(), static_cast<std::uint32_t>(info.size()));
  }
  if (g_parent_extender != nullptr) {
    g_parent_extender(tif);
  }
}

void register_tags_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    XTIFFInitialize();
    g_parent_extender = TIFFSetTagExtender(add_gdal_tags);
  });
}

// Band names and units as GDAL reads them from its metadata tag.
std::string gdal_metadata(const MapTable& t) {
  std::string xml = "<GDALMetadata>\n";
  int band = 0;
  for (const auto& c : t.columns()) {
    const std::string s = std::to_string(band++);
    xml += "  <Item name=\"DESCRIPTION\" sample=\"" + s + "\" role=\"description\">" + c.name +
           "</Item>\n";
    xml +=
        "  <Item name=\"UNITTYPE\" sample=\"" + s + "\" role=\"unittype\">" + c.unit + "</Item>\n";
  }
  xml += std::string("  <Item name=\"TERRASTAT_MAP\">") +
         (t.is_terrain() ? "terrain" : "traversability") + "</Item>\n</GDALMetadata>";
  return xml;
}

// Frees the TIFF and its GeoTIFF key set on every path out.
struct TiffHandles {
  TIFF* tif = nullptr;
  GTIF* gtif = nullptr;
  TiffHandles() = default;
  TiffHandles(const TiffHandles&) = delete;
  TiffHandles& operator=(const TiffHandles&) = delete;
  TiffHandles(TiffHandles&&) = delete;
  TiffHandles& operator=(TiffHandles&&) = delete;
  ~TiffHandles() { close(); }
  void close() {
    if (gtif != nullptr) {
      GTIFFree(gtif);
      gtif = nullptr;
    }
    if (tif != nullptr) {
      XTIFFClose(tif);
      tif = nullptr;
    }
  }
};

bool set_layout(TIFF* tif, const MapTable& t, std::uint32_t rows_per_strip) {
  const auto bands = static_cast<std::uint16_t>(t.columns().size());
  bool ok = TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(t.grid().nx)) != 0;
  ok = ok && TIFFSetField(tif, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(t.grid().ny)) != 0;
  ok = ok && TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, bands) != 0;
  ok = ok && TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 32) != 0;
  ok = ok && TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP) != 0;
  ok = ok && TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_SEPARATE) != 0;
  ok = ok && TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK) != 0;
  if (bands > 1) {
    const std::vector<std::uint16_t> extra(bands - 1U, EXTRASAMPLE_UNSPECIFIED);
    ok = ok && TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, static_cast<std::uint16_t>(bands - 1U),
                            extra.data()) != 0;
  }
  ok = ok && TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, rows_per_strip) != 0;
  if (TIFFIsCODECConfigured(COMPRESSION_ADOBE_DEFLATE) != 0) {
    ok = ok && TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE) != 0;
  }
  return ok;
}

// Without a geodetic origin: a local engineering CRS in metres.
bool set_local_crs(GTIF* gtif) {
  bool ok = GTIFKeySet(gtif, GTModelTypeGeoKey, TYPE_SHORT, 1, KvUserDefined) != 0;
  ok = ok && GTIFKeySet(gtif, GTRasterTypeGeoKey, TYPE_SHORT, 1, RasterPixelIsArea) != 0;
  ok = ok && GTIFKeySet(gtif, GTCitationGeoKey, TYPE_ASCII, 0,
                        "terrastat map frame (local ENU about the first INS fix; no geodetic "
                        "origin in the map file)") != 0;
  return ok && GTIFKeySet(gtif, ProjLinearUnitsGeoKey, TYPE_SHORT, 1, Linear_Meter) != 0;
}

// The scale at the natural origin that makes the projection's metres the map frame's: the
// map frame measures at the origin's height h, the projection on the ellipsoid, where the
// same angle spans R / (R + h) of the distance (R the Gaussian mean radius sqrt(M N) at the
// origin's latitude). A scale of (R + h) / R puts map-frame metres on the grid (the
// inverse of the surveyors' elevation factor). With 1, a map at 200 m would be 31 ppm too
// small on the projection: 2.2 mm at 70 m from the origin.
double scale_at_origin(const MapGeodeticOrigin& o) {
  constexpr double kA = 6378137.0;                     // WGS-84 semi-major axis (m)
  constexpr double kF = 1.0 / 298.257223563;           // WGS-84 flattening
  constexpr double kE2 = kF * (2.0 - kF);              // first eccentricity squared
  constexpr double kRadPerDeg = 0.017453292519943295;  // pi / 180
  const double s = std::sin(o.latitude_deg * kRadPerDeg);
  const double w = 1.0 - kE2 * s * s;
  const double n = kA / std::sqrt(w);                      // prime vertical radius
  const double m = kA * (1.0 - kE2) / (w * std::sqrt(w));  // meridian radius
  const double r = std::sqrt(m * n);
  return (r + o.height_m) / r;
}

// With one: transverse Mercator on WGS 84 about the origin (user-defined projection keys,
// GeoTIFF 1.1 section 7.5.4), scaled to the origin's height.
bool set_tm_crs(GTIF* gtif, const MapGeodeticOrigin& o) {
  char name[160];
  std::snprintf(name, sizeof name,
                "terrastat map frame: transverse Mercator about %.9f, %.9f (WGS 84)",
                o.latitude_deg, o.longitude_deg);
  bool ok = GTIFKeySet(gtif, GTModelTypeGeoKey, TYPE_SHORT, 1, ModelTypeProjected) != 0;
  ok = ok && GTIFKeySet(gtif, GTRasterTypeGeoKey, TYPE_SHORT, 1, RasterPixelIsArea) != 0;
  ok = ok && GTIFKeySet(gtif, GTCitationGeoKey, TYPE_ASCII, 0, name) != 0;
  ok = ok && GTIFKeySet(gtif, GeographicTypeGeoKey, TYPE_SHORT, 1, GCS_WGS_84) != 0;
  ok = ok && GTIFKeySet(gtif, GeogAngularUnitsGeoKey, TYPE_SHORT, 1, Angular_Degree) != 0;
  ok = ok && GTIFKeySet(gtif, ProjectedCSTypeGeoKey, TYPE_SHORT, 1, KvUserDefined) != 0;
  ok = ok && GTIFKeySet(gtif, PCSCitationGeoKey, TYPE_ASCII, 0, name) != 0;
  ok = ok && GTIFKeySet(gtif, ProjectionGeoKey, TYPE_SHORT, 1, KvUserDefined) != 0;
  ok = ok && GTIFKeySet(gtif, ProjCoordTransGeoKey, TYPE_SHORT, 1, CT_TransverseMercator) != 0;
  ok = ok && GTIFKeySet(gtif, ProjLinearUnitsGeoKey, TYPE_SHORT, 1, Linear_Meter) != 0;
  ok = ok && GTIFKeySet(gtif, ProjNatOriginLatGeoKey, TYPE_DOUBLE, 1, o.latitude_deg) != 0;
  ok = ok && GTIFKeySet(gtif, ProjNatOriginLongGeoKey, TYPE_DOUBLE, 1, o.longitude_deg) != 0;
  ok = ok && GTIFKeySet(gtif, ProjScaleAtNatOriginGeoKey, TYPE_DOUBLE, 1, scale_at_origin(o)) != 0;
  ok = ok && GTIFKeySet(gtif, ProjFalseEastingGeoKey, TYPE_DOUBLE, 1, 0.0) != 0;
  return ok && GTIFKeySet(gtif, ProjFalseNorthingGeoKey, TYPE_DOUBLE, 1, 0.0) != 0;
}

bool set_georeference(TIFF* tif, GTIF* gtif, const MapTable& t, const MapGeodeticOrigin& geo) {
  const GridSpec& g = t.grid();
  const double x_min = static_cast<double>(g.origin.x) * g.resolution_m;
  const double y_max = static_cast<double>(g.origin.y + g.ny) * g.resolution_m;
  std::array<double, 3> scale{g.resolution_m, g.resolution_m, 0.0};
  std::array<double, 6> tie{0.0, 0.0, 0.0, x_min, y_max, 0.0};
  bool ok = TIFFSetField(tif, TIFFTAG_GEOPIXELSCALE, 3, scale.data()) != 0;
  ok = ok && TIFFSetField(tif, TIFFTAG_GEOTIEPOINTS, 6, tie.data()) != 0;
  ok = ok && (geo.set ? set_tm_crs(gtif, geo) : set_local_crs(gtif));
  ok = ok && GTIFWriteKeys(gtif) != 0;
  const std::string meta = gdal_metadata(t);
  ok = ok && TIFFSetField(tif, TIFFTAG_GDAL_METADATA, meta.c_str()) != 0;
  ok = ok && TIFFSetField(tif, TIFFTAG_GDAL_NODATA, "nan") != 0;
  return ok;
}

// Each band in strips of `rows` raster rows; raster row 0 is the map's northernmost row.
bool write_bands(TIFF* tif, const MapTable& t, std::uint32_t rows) {
  const auto nx = static_cast<std::size_t>(t.grid().nx);
  const auto ny = static_cast<std::uint32_t>(t.grid().ny);
  const std::uint32_t strips = (ny + rows - 1) / rows;
  std::vector<float> strip(nx * rows);
  for (std::size_t band = 0; band < t.columns().size(); ++band) {
    for (std::uint32_t s = 0; s < strips; ++s) {
      const std::uint32_t r0 = s * rows;
      const std::uint32_t nr = std::min(rows, ny - r0);
      for (std::uint32_t r = 0; r < nr; ++r) {
        const std::size_t map_row = ny - 1U - (r0 + r);
        for (std::size_t x = 0; x < nx; ++x) {
          strip[r * nx + x] = static_cast<float>(t.value(band, map_row * nx + x));
        }
      }
      const auto index = static_cast<std::uint32_t>(band * strips + s);
      const auto bytes = static_cast<tmsize_t>(nr * nx * sizeof(float));
      if (TIFFWriteEncodedStrip(tif, index, strip.data(), bytes) != bytes) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

std::string write_geotiff(const MapTable& t, ByteSink& sink, const MapGeodeticOrigin& geodetic) {
  register_tags_once();
  MemoryFile file;
  TiffHandles h;
  h.tif = XTIFFClientOpen("terrastat-export.tif", "w", &file, mem_read, mem_write, mem_seek,
                          mem_close, mem_size, mem_map, mem_unmap);
  if (h.tif == nullptr) {
    return "libtiff could not start a file";
  }
  h.gtif = GTIFNew(h.tif);
  if (h.gtif == nullptr) {
    return "libgeotiff could not attach to the file";
  }
  // About 64 KiB of float32 per strip, at least one row.
  const auto row_bytes = static_cast<std::uint32_t>(t.grid().nx) * 4U;
  const std::uint32_t rows = std::max<std::uint32_t>(1, 65536U / std::max(row_bytes, 1U));
  if (!set_layout(h.tif, t, rows) || !set_georeference(h.tif, h.gtif, t, geodetic)) {
    return "libtiff refused a GeoTIFF tag";
  }
  if (!write_bands(h.tif, t, rows)) {
    return "libtiff failed to encode a strip";
  }
  if (TIFFWriteDirectory(h.tif) == 0) {
    return "libtiff failed to write the directory";
  }
  h.close();
  if (!sink.write(std::as_bytes(std::span(file.bytes.data(), file.bytes.size())))) {
    return "writing the GeoTIFF failed";
  }
  return {};
}

}  // namespace terrastat::exporter
