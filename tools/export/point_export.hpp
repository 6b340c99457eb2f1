#pragma once
// A map table (map_table.hpp) as per-cell text and point clouds. Only known cells are
// written (an unknown cell has no statistics to carry); each row or point is one cell
// centre in the map frame (local ENU, metres).
//  * CSV: header `x_m,y_m,cell_x,cell_y,<columns>`, one row per known cell in row-major
//    order, numbers with 17 significant digits (a double read back is the same double).
//  * PCD v0.7, DATA binary: fields x y z then the columns, all float32 (what PCL's readers
//    and viewers expect); z is the cell's mean elevation (0 for a traversability map).
//  * PLY 1.0, binary_little_endian: one `vertex` element with the same float32 properties.
// The sinks see the whole file in order, in chunks; a false return means a write failed
// (the caller's sink knows why) and the caller must discard the output.
// Allocates a bounded buffer (64 KiB); not for real-time paths.
#include "core/common/byte_io.hpp"
#include "tools/export/map_table.hpp"

namespace terrastat::exporter {

bool write_csv(const MapTable& table, ByteSink& sink);
bool write_pcd(const MapTable& table, ByteSink& sink);
bool write_ply(const MapTable& table, ByteSink& sink);

}  // namespace terrastat::exporter
