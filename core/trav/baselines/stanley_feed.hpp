#pragma once
// The adapter that feeds the Stanley-style baseline's return store from the terrain map's
// accepted-return hook (TerrainMap::ingest(..., ReturnSink*)), so the point-pair test sees
// exactly the returns the map did, and all the analyses run on the same replay. Runs inside
// ingest on the map task: ReturnStore::add allocates nothing and never blocks. The store
// must follow the map's block window (follow(map.block_window().origin())) after a scroll.
#include "core/terrain/return_sink.hpp"
#include "core/trav/baselines/stanley.hpp"

namespace terrastat {

class StanleyFeed final : public ReturnSink {
 public:
  explicit StanleyFeed(ReturnStore& store) noexcept : store_(&store) {}
  void absorb(double x, double y, double z, TimeNs t_ns) noexcept override {
    store_->add(x, y, z, t_ns);
  }

 private:
  ReturnStore* store_;  // not owned; outlives the feed
};

}  // namespace terrastat
