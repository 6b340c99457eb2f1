#include "core/trav/baselines/stanley.hpp"

#include <cmath>
#include <stdexcept>

#include "core/trav/step/obstacle_probability.hpp"

namespace terrastat {

const char* check_config(const StanleyConfig& c) noexcept {
  if (!(c.delta_m > 0.0) || !std::isfinite(c.delta_m)) {
    return "stanley: delta_m must be a positive number of metres";
  }
  if (!(c.sigma0_m > 0.0) || !std::isfinite(c.sigma0_m) || !(c.drift_var_m2_per_s >= 0.0) ||
      !std::isfinite(c.drift_var_m2_per_s)) {
    return "stanley: sigma0_m must be positive and drift_var_m2_per_s non-negative";
  }
  if (!(c.max_age_s > 0.0) || !std::isfinite(c.max_age_s)) {
    return "stanley: max_age_s must be positive";
  }
  if (c.capacity < 2 || c.capacity > 64) {
    return "stanley: capacity must be in 2..64 returns per cell";
  }
  return nullptr;
}

namespace {
StanleyConfig checked(const StanleyConfig& c) {
  if (const char* why = check_config(c)) {
    throw std::invalid_argument(why);
  }
  return c;
}
}  // namespace

ReturnStore::ReturnStore(std::int32_t nx, std::int32_t ny, CellIndex origin, double resolution_m,
                         const StanleyConfig& config)
    : window_(nx, ny, origin),
      resolution_(resolution_m),
      capacity_(checked(config).capacity),
      returns_(window_.cell_count() * capacity_),
      count_(window_.cell_count(), 0),
      next_(window_.cell_count(), 0) {}

bool ReturnStore::add(double x, double y, double z, TimeNs t_ns) noexcept {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    ++dropped_invalid_;
    return false;
  }
  const double fx = std::floor(x / resolution_);
  const double fy = std::floor(y / resolution_);
  if (!(std::fabs(fx) < 2e9 && std::fabs(fy) < 2e9)) {
    ++dropped_outside_;
    return false;
  }
  const CellIndex g{static_cast<std::int32_t>(fx), static_cast<std::int32_t>(fy)};
  if (!window_.contains(g)) {
    ++dropped_outside_;
    return false;
  }
  const std::size_t s = window_.slot(g);
  std::uint32_t& n = count_[s];
  if (n < capacity_) {
    returns_[s * capacity_ + n] = TimedReturn{z, t_ns};
    ++n;
    return true;
  }
  std::uint32_t& k = next_[s];
  returns_[s * capacity_ + k] = TimedReturn{z, t_ns};
  k = k + 1 == capacity_ ? 0 : k + 1;
  ++overwritten_;
  return true;
}

void ReturnStore::follow(CellIndex origin) noexcept {
  window_.move_to(origin, [&](CellIndex, std::size_t s) {
    count_[s] = 0;
    next_[s] = 0;
  });
}

StanleyAnalysis::StanleyAnalysis(const ReturnStore& store, const StanleyConfig& config)
    : config_(checked(config)),
      layer_(store.window().nx(), store.window().ny(), store.window().origin(),
             store.resolution()) {}

TravCell StanleyAnalysis::cell(std::span<const TimedReturn> r, TimeNs now_ns) const noexcept {
  TravCell out;
  const auto max_age = static_cast<TimeNs>(config_.max_age_s * 1e9);
  const double base = 2.0 * config_.sigma0_m * config_.sigma0_m;
  double sum = 0.0;
  std::uint32_t fresh = 0;
  StepProbability best{0.0, 1.0};
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (now_ns - r[i].t_ns > max_age) {
      continue;
    }
    ++fresh;
    sum += r[i].z;
    for (std::size_t j = i + 1; j < r.size(); ++j) {
      if (now_ns - r[j].t_ns > max_age) {
        continue;
      }
      const double dt = std::fabs(static_cast<double>(r[i].t_ns - r[j].t_ns)) * 1e-9;
      const double d = std::fabs(r[i].z - r[j].z);
      const double s2 = base + config_.drift_var_m2_per_s * dt;
      const StepProbability p = step_probability(d, s2, config_.delta_m);
      if (p.p_flat < best.p_flat) {
        best = p;
        out.dz_m = static_cast<float>(d);
        out.sigma2_m2 = static_cast<float>(s2);
      }
    }
  }
  out.returns = fresh;
  if (fresh < 2) {
    return out;
  }
  out.state = TravState::kKnown;
  out.p_obstacle = static_cast<float>(best.p_obstacle);
  out.p_flat = static_cast<float>(best.p_flat);
  out.mean_z_m = static_cast<float>(sum / fresh);
  return out;
}

void StanleyAnalysis::run(const ReturnStore& store, TimeNs now_ns) noexcept {
  RingWindow& w = layer_.mutable_window();
  if (store.window().nx() != w.nx() || store.window().ny() != w.ny()) {
    return;
  }
  w.move_to(store.window().origin(), [](CellIndex, std::size_t) {});
  std::span<TravCell> cells = layer_.mutable_slots();
  for (std::size_t s = 0; s < cells.size(); ++s) {
    cells[s] = cell(store.returns_at(s), now_ns);
  }
}

}  // namespace terrastat
