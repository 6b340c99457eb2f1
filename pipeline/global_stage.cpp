#include "pipeline/global_stage.hpp"

namespace terrastat::pipeline {

const char* check_config(const GlobalStageConfig& c) noexcept {
  if (c.checkpoint_period_ns < 0) {
    return "global_tiles.checkpoint_period_s must be >= 0";
  }
  if (c.dense_budget_mib == 0) {
    return "global_tiles.dense_budget_mib must be > 0";
  }
  return nullptr;
}

GlobalStageConfig at_resolutions(GlobalStageConfig c, const TerrainMapConfig& local) noexcept {
  c.terrain.resolution_m = local.resolution_m;
  c.trav.resolution_m = local.resolution_m * local.block_cells;
  return c;
}

GlobalStage::GlobalStage(const GlobalStageConfig& config, TileStore* store)
    : config_(config),
      store_(store),
      terrain_(std::make_unique<TiledTerrainMap>(config.terrain, store)),
      trav_(std::make_unique<TiledTravMap>(config.trav, store)) {}

std::string GlobalStage::start(GlobalStart how) {
  if (store_ == nullptr) {
    return {};
  }
  if (how == GlobalStart::kResumeOrFresh) {
    std::string err = terrain_->resume_or_fresh(&resumed_terrain_);
    return err.empty() ? trav_->resume_or_fresh(&resumed_trav_) : err;
  }
  std::string err = how == GlobalStart::kResume ? terrain_->resume() : terrain_->open_fresh();
  if (err.empty()) {
    err = how == GlobalStart::kResume ? trav_->resume() : trav_->open_fresh();
  }
  resumed_terrain_ = resumed_trav_ = err.empty() && how == GlobalStart::kResume;
  return err;
}

std::size_t GlobalStage::drain(CellRing& cells, TravRing& trav, std::size_t max_items) noexcept {
  std::size_t n = 0;
  CellHandover c;
  for (std::size_t i = 0; i < max_items && cells.pop(c); ++i) {
    terrain_->absorb(c.cell, c.stats);
    ++n;
  }
  counters_.cells += n;
  std::size_t m = 0;
  TravHandover t;
  for (std::size_t i = 0; i < max_items && trav.pop(t); ++i) {
    trav_->absorb(t.cell, t.result);
    ++m;
  }
  counters_.trav_cells += m;
  ++counters_.drains;
  return n + m;
}

void GlobalStage::drain_all(CellRing& cells, TravRing& trav) noexcept {
  // Bounded: each pass absorbs at least one item or ends, and the producers are stopped.
  while (drain(cells, trav, kCellRingCapacity) != 0) {
  }
}

bool GlobalStage::checkpoint() noexcept {
  if (store_ == nullptr) {
    ++counters_.checkpoints_skipped;
    return false;
  }
  // Both maps, even when the first fails: each keeps its own previous checkpoint.
  const bool a = terrain_->checkpoint().ok;
  const bool b = trav_->checkpoint().ok;
  if (a && b) {
    ++counters_.checkpoints;
  } else {
    ++counters_.checkpoint_failures;
  }
  return a && b;
}

std::unique_ptr<GlobalTerrainMap> GlobalStage::dense_terrain(std::string& error) {
  const auto b = terrain_->known_bounds();
  // An empty map (nothing handed over yet) is one empty tile at the origin, so that the
  // single-file output of a run without data still exists and loads.
  const std::int32_t n = terrain_->config().tile_cells;
  const GridSpec w = b ? *b : GridSpec{CellIndex{0, 0}, n, n, terrain_->config().resolution_m};
  return terrain_->to_dense(w, config_.dense_budget_mib, error);
}

std::unique_ptr<GlobalTravMap> GlobalStage::dense_trav(std::string& error) {
  const auto b = trav_->known_bounds();
  // An empty map (nothing handed over yet) is one empty tile at the origin, so that the
  // single-file output of a run without data still exists and loads.
  const std::int32_t n = trav_->config().tile_cells;
  const GridSpec w = b ? *b : GridSpec{CellIndex{0, 0}, n, n, trav_->config().resolution_m};
  return trav_->to_dense(w, config_.dense_budget_mib, error);
}

}  // namespace terrastat::pipeline
