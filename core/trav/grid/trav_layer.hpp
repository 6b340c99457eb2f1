#pragma once
// A window of traversability cells on the same ring rule as the terrain map's blocks:
// global coarse cell g is stored at slot (g mod n). Each analysis owns one.
//
// Change tracking, for readers that keep a copy per slot and bring it up to date (the
// published cost snapshot, pipeline/snapshot_cells.hpp): version() rises with every write; a
// reader that copied every slot when the version was v must copy again the slots whose
// stamp is above v, and everything when whole_change() is above v. Writes through set()
// stamp their slot (and its storage row); mutable_slots() hands out the whole layer and so
// counts as changing every slot. Moving the window changes no slot's content (the ring
// rule), so mutable_window() is not a change. One thread: the writer and such readers run on
// the thread that owns the layer.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/terrain/ring_window.hpp"
#include "core/trav/grid/trav_cell.hpp"

namespace terrastat {

class TravLayer {
 public:
  TravLayer(std::int32_t nx, std::int32_t ny, CellIndex origin, double resolution_m)
      : window_(nx, ny, origin),
        resolution_(resolution_m),
        cells_(window_.cell_count()),
        stamp_(window_.cell_count(), 0),
        row_stamp_(static_cast<std::size_t>(window_.ny()), 0) {}

  // Bytes the constructor allocates for an nx × ny window (the memory report): a cell and a
  // stamp per slot, a stamp per row.
  [[nodiscard]] static constexpr std::size_t bytes_for(std::int32_t nx, std::int32_t ny) noexcept {
    const auto n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    return n * (sizeof(TravCell) + sizeof(std::uint64_t)) +
           static_cast<std::size_t>(ny) * sizeof(std::uint64_t);
  }

  [[nodiscard]] const RingWindow& window() const noexcept { return window_; }
  [[nodiscard]] double resolution() const noexcept { return resolution_; }
  [[nodiscard]] const TravCell* find(CellIndex g) const noexcept {
    return window_.contains(g) ? &cells_[window_.slot(g)] : nullptr;
  }
  [[nodiscard]] std::span<const TravCell> slots() const noexcept { return cells_; }

  // Change tracking (above). Versions start at 1 with a whole change (a new layer), so a
  // reader that has seen version 0 copies everything.
  [[nodiscard]] std::uint64_t version() const noexcept { return version_; }
  [[nodiscard]] std::uint64_t whole_change() const noexcept { return whole_; }
  // Per slot and per storage row (window().nx() slots each): the version of the last set().
  [[nodiscard]] std::span<const std::uint64_t> stamps() const noexcept { return stamp_; }
  [[nodiscard]] std::span<const std::uint64_t> row_stamps() const noexcept { return row_stamp_; }

  // For the analyses that fill it. set() writes the slot at storage column and row slot_xy
  // (RingWindow::slot_xy) and stamps it; mutable_slots() is a whole change.
  void set(CellIndex slot_xy, const TravCell& c) noexcept {
    const std::size_t s = window_.slot_of_xy(slot_xy);
    cells_[s] = c;
    const std::uint64_t v = ++version_;
    stamp_[s] = v;
    row_stamp_[static_cast<std::size_t>(slot_xy.y)] = v;
  }
  [[nodiscard]] RingWindow& mutable_window() noexcept { return window_; }
  [[nodiscard]] std::span<TravCell> mutable_slots() noexcept {
    whole_ = ++version_;
    return cells_;
  }

 private:
  RingWindow window_;
  double resolution_;
  std::vector<TravCell> cells_;  // allocated once
  std::vector<std::uint64_t> stamp_;
  std::vector<std::uint64_t> row_stamp_;
  std::uint64_t version_ = 1;
  std::uint64_t whole_ = 1;
};

}  // namespace terrastat
