#pragma once
// terrastat can-decode's images (cmd_can_decode.cpp): a snapshot the CAN cost receiver
// rebuilt (core/cancost/rx) as a raster in the vehicle frame, forward up, on the hybrid
// image's colours (viridis up to lethal_p, lethal and unknown as trav_render.hpp has them);
// the figure around it (titles, cost bar, legend, scale bar, forward arrow); a strip of
// several side by side. PNGs are written atomically (never a partial file); a failure is
// printed on stderr prefixed "can-decode:" and returned as false. Allocates (images); off
// any real-time path; one thread.
#include <string>
#include <vector>

#include "core/cancost/rx/cost_receiver.hpp"
#include "tools/render/image.hpp"

namespace terrastat::cli::can_images {

// The receiver's current region, `px` pixels a cell (px >= 1).
render::Image render_region(const cancost::rx::CostReceiver& r, int px);

// The figure around a region raster (or a strip of them) of header `h`, titled `what`
// with the log's name `input`.
render::Image region_figure(const render::Image& raster, const cancost::rx::RegionHeader& h, int px,
                            std::string what, const std::string& input);

// `img` as a PNG at `path`.
bool write_png_atomic(const render::Image& img, const std::string& path);

// `imgs` side by side (rasters of 2 px a cell, the last one's header), as a figure at
// `path`; true with nothing written when there are none.
bool write_strip(const std::vector<render::Image>& imgs, const cancost::rx::RegionHeader& header,
                 const std::string& input, const std::string& path);

}  // namespace terrastat::cli::can_images
