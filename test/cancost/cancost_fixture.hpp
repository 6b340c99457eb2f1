#pragma once
// Shared pieces of the cost-cell tests: random traversability layers, the adapter to a
// snapshot, and an independent reference sampler (the test's own trigonometry, not
// region.cpp's) for what each region cell must hold.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/cancost/cost_encoder.hpp"
#include "core/cancost/quantise.hpp"
#include "core/cancost/rx/cost_receiver.hpp"
#include "core/cancost/trav_snapshot.hpp"
#include "core/cancost/wire/bits.hpp"
#include "core/cancost/wire/e2e.hpp"
#include "core/trav/grid/trav_layer.hpp"

namespace terrastat::test::cancost {

using namespace terrastat::cancost;  // NOLINT(google-build-using-namespace)

// A layer of nx x ny cells at res with a random mix: ~20 % unknown, ~10 % lethal, the rest
// a random P(O) in [0, 1).
inline TravLayer random_layer(std::mt19937& rng, std::int32_t nx, std::int32_t ny, CellIndex origin,
                              double res) {
  TravLayer layer(nx, ny, origin, res);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  for (TravCell& c : layer.mutable_slots()) {
    const float kind = u(rng);
    c.state = kind < 0.2F ? TravState::kUnknown : TravState::kKnown;
    c.p_obstacle = kind < 0.3F ? 0.95F : u(rng) * 0.99F;
    c.p_flat = 1.0F - c.p_obstacle;
  }
  return layer;
}

// Owns the spans a snapshot of a layer points into.
struct LayerSnapshot {
  std::vector<float> p;
  std::vector<CellClass> cls;
  CostSnapshot snap;
  LayerSnapshot(const TravLayer& layer, double p_max, double vx, double vy, double yaw,
                TimeNs stamp_ns)
      : p(layer.slots().size()), cls(layer.slots().size()) {
    snap = snapshot_from_layer(layer, p_max, p, cls);
    snap.vehicle_x_m = vx;
    snap.vehicle_y_m = vy;
    snap.vehicle_yaw_rad = yaw;
    snap.stamp_vehicle_ns = stamp_ns;
  }
};

// What cell (i, j) of a received region must hold: the layer's cell under the cell centre
// computed from the header the receiver rebuilt, quantised by the header's scale.
inline std::uint8_t expected_code(const TravLayer& layer, const rx::RegionHeader& h,
                                  std::uint32_t i, std::uint32_t j, double p_max) {
  const double th = h.heading_raw * (2.0 * 3.14159265358979323846 / 65536.0);
  const double res = h.resolution_mm * 1e-3;
  const double u = (i + 0.5) * res;
  const double v = (j + 0.5) * res;
  const double x = h.origin_x_cm * 0.01 + std::cos(th) * u - std::sin(th) * v;
  const double y = h.origin_y_cm * 0.01 + std::sin(th) * u + std::cos(th) * v;
  const CellIndex g{static_cast<std::int32_t>(std::floor(x / layer.resolution())),
                    static_cast<std::int32_t>(std::floor(y / layer.resolution()))};
  const TravCell* c = layer.find(g);
  if (c == nullptr || !c->known()) {
    return kCodeUnknown;
  }
  const double lethal = h.scale.lethal_raw / 250.0;
  if (static_cast<double>(c->p_obstacle) >= p_max || static_cast<double>(c->p_obstacle) >= lethal) {
    return kCodeLethal;
  }
  const auto bin = static_cast<int>(std::floor(c->p_obstacle / lethal * h.scale.levels));
  return static_cast<std::uint8_t>(std::min(bin, static_cast<int>(h.scale.levels) - 1));
}

inline void feed(rx::CostReceiver& r, const WireFrame& f, std::uint32_t now_ms,
                 rx::FrameResult* last = nullptr) {
  const auto res = r.on_frame(f.id, f.extended, f.fd, f.data, f.len, now_ms);
  if (last != nullptr) {
    *last = res;
  }
}

inline rx::ReceiverConfig receiver_config(const CanOutputConfig& c) {
  rx::ReceiverConfig rc;
  rc.base_id = c.base_id;
  rc.extended_ids = c.extended_ids;
  rc.fd = c.fd;
  rc.max_age_ms = 500;
  return rc;
}

inline OutputHealth healthy() {
  OutputHealth h;
  h.ins = InsHealth::ok;
  h.lidar_ok = true;
  h.time_synced = true;
  h.map_valid = true;
  h.inhibit = false;
  return h;
}

}  // namespace terrastat::test::cancost
