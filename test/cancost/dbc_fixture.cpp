// Writes what the DBC test (dbc_check.py) compares: a candump log written by the
// CostTransmitter through a CandumpLogPort, the values every signal must decode to --
// computed here from the encoder's inputs (layer, pose, health, configuration) with this
// file's own arithmetic -- and the signal positions of core/cancost/wire/layout.hpp.
// Usage: cancost_dbc_fixture OUT_DIR classic|fd
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

#include "hal/can/candump_log.hpp"
#include "hal/can/cost_transmitter.hpp"
#include "hal/storage/atomic_file.hpp"
#include "test/cancost/cancost_fixture.hpp"

using namespace terrastat;                 // NOLINT(google-build-using-namespace)
using namespace terrastat::test::cancost;  // NOLINT(google-build-using-namespace)

namespace {

void layout_row(std::ofstream& o, const char* msg, const char* sig, const Field& f, bool fd,
                double factor = 1.0, int mux = -1) {
  o << msg << (fd ? "Fd" : "") << ',' << sig << ',' << (fd ? fd_bit(f.start) : f.start) << ','
    << f.len << ',' << (f.is_signed ? 1 : 0) << ',' << factor << ',' << mux << '\n';
}

void write_layout(const std::string& path, bool fd) {
  std::ofstream o(path);
  o.precision(17);
  const char* reasons[] = {"InsStale",       "InsBad",          "LidarStale",        "TimeUnsynced",
                           "MapInvalid",     "DeadlineMiss",    "Overrun",           "Inhibit",
                           "BudgetExceeded", "BusOffRecovered", "LinkDownRecovered", "TxDropped",
                           "SnapshotStale",  "RefreshRunning",  "NoSnapshot"};
  layout_row(o, "TsCostStatus", "OutputState", status::kOutputState, fd);
  for (unsigned i = 0; i < 15; ++i) {
    const std::string name = std::string("Reason_") + reasons[i];
    layout_row(o, "TsCostStatus", name.c_str(), Field{status::kReasons.start + i, 1, false}, fd);
  }
  layout_row(o, "TsCostStatus", "Seq", status::kSeq, fd);
  layout_row(o, "TsCostStatus", "DeadlineMisses", status::kDeadlineMisses, fd);
  layout_row(o, "TsCostStatus", "Overruns", status::kOverruns, fd);
  layout_row(o, "TsCostStatus", "BusOffCount", status::kBusOffCount, fd);
  layout_row(o, "TsCostStatus", "LinkDownCount", status::kLinkDownCount, fd);
  layout_row(o, "TsCostHeader", "Page", header::kPage, fd);
  layout_row(o, "TsCostHeader", "Seq", header::kSeq, fd);
  layout_row(o, "TsCostHeader", "TimestampMs", header::kTimestampMs, fd, 1.0, 0);
  layout_row(o, "TsCostHeader", "CostLevels", header::kCostLevels, fd, 1.0, 0);
  layout_row(o, "TsCostHeader", "RefreshStarted", header::kRefreshFlag, fd, 1.0, 0);
  layout_row(o, "TsCostHeader", "OriginX", header::kOriginX, fd, kPositionScaleM, 1);
  layout_row(o, "TsCostHeader", "CellsX", header::kCellsX, fd, 1.0, 1);
  layout_row(o, "TsCostHeader", "OriginY", header::kOriginY, fd, kPositionScaleM, 2);
  layout_row(o, "TsCostHeader", "CellsY", header::kCellsY, fd, 1.0, 2);
  layout_row(o, "TsCostHeader", "Heading", header::kHeading, fd, kHeadingScaleRad, 3);
  layout_row(o, "TsCostHeader", "Resolution", header::kResolution, fd, kResolutionScaleM, 3);
  layout_row(o, "TsCostHeader", "LethalP", header::kLethalP, fd, kLethalScale, 3);
  layout_row(o, "TsCostHeader", "VehicleX", header::kVehicleX, fd, kPositionScaleM, 4);
  layout_row(o, "TsCostHeader", "VehicleY", header::kVehicleY, fd, kPositionScaleM, 5);
  layout_row(o, "TsCostCells", "BlockIndex", cells::kBlockIndex, fd);
  layout_row(o, "TsCostCells", "Seq", cells::kSeq, fd);
  const unsigned n = fd ? cells::kPerFdFrame : cells::kPerClassicFrame;
  for (unsigned k = 0; k < n; ++k) {
    const std::string name = "Cell" + std::to_string(k);
    layout_row(o, "TsCostCells", name.c_str(),
               Field{cells::kFirstCellBit + k * cells::kCellBits, cells::kCellBits, false}, fd);
  }
  layout_row(o, "TsCostCommit", "Truncated", Field{commit::kFlags.start, 1, false}, fd);
  layout_row(o, "TsCostCommit", "RefreshDone", Field{commit::kFlags.start + 1, 1, false}, fd);
  layout_row(o, "TsCostCommit", "Seq", commit::kSeq, fd);
  layout_row(o, "TsCostCommit", "CellFrames", commit::kCellFrames, fd);
  layout_row(o, "TsCostCommit", "RegionCrc", commit::kRegionCrc, fd);
  layout_row(o, "TsCostCommit", "PendingBlocks", commit::kPendingBlocks, fd);
}

// Header values from the inputs: heading rounded to 2 pi / 65536, the pose to 0.01 m, the
// corner (-behind, -width/2) turned by the rounded heading, rounded to 0.01 m.
rx::RegionHeader expect_header(std::ofstream& hdr, unsigned seq, const CanOutputConfig& cfg,
                               double yaw, double vx, double vy, TimeNs stamp) {
  double turns = std::fmod(yaw / (2 * std::numbers::pi), 1.0);
  turns += turns < 0 ? 1 : 0;
  const long hq = std::lround(turns * 65536.0) & 0xFFFF;
  const double th = static_cast<double>(hq) * 2 * std::numbers::pi / 65536.0;
  const double pvx = std::round(vx * 100) / 100;
  const double pvy = std::round(vy * 100) / 100;
  const double cx = -cfg.roi_behind_m;
  const double cy = -0.5 * cfg.roi_width_m;
  const double ox = std::round((pvx + std::cos(th) * cx - std::sin(th) * cy) * 100) / 100;
  const double oy = std::round((pvy + std::sin(th) * cx + std::cos(th) * cy) * 100) / 100;
  hdr << seq << ",TimestampMs," << stamp / kNsPerMs << '\n'
      << seq << ",CostLevels," << cfg.cost_levels << '\n'
      << seq << ",OriginX," << ox << '\n'
      << seq << ",OriginY," << oy << '\n'
      << seq << ",CellsX," << std::lround((cfg.roi_ahead_m + cfg.roi_behind_m) / 0.4) << '\n'
      << seq << ",CellsY," << std::lround(cfg.roi_width_m / 0.4) << '\n'
      << seq << ",Heading," << th << '\n'
      << seq << ",Resolution," << cfg.roi_resolution_m << '\n'
      << seq << ",LethalP," << cfg.lethal_p << '\n'
      << seq << ",VehicleX," << pvx << '\n'
      << seq << ",VehicleY," << pvy << '\n';
  rx::RegionHeader rh;
  rh.origin_x_cm = static_cast<std::int32_t>(std::lround(ox * 100));
  rh.origin_y_cm = static_cast<std::int32_t>(std::lround(oy * 100));
  rh.heading_raw = static_cast<std::uint16_t>(hq);
  rh.resolution_mm = 400;
  rh.scale = code_scale(cfg.cost_levels, cfg.lethal_p);
  return rh;
}

void expect_status(std::ofstream& sta, unsigned seq, const OutputHealth& h) {
  sta << seq << ",OutputState," << (h.ins == InsHealth::stale ? 1 : 0) << '\n'
      << seq << ",Reason_InsStale," << (h.ins == InsHealth::stale ? 1 : 0) << '\n'
      << seq << ",Reason_Inhibit,0\n"
      << seq << ",Reason_MapInvalid,0\n"
      << seq << ",Seq," << seq << '\n'
      << seq << ",DeadlineMisses," << (h.deadline_misses % 256) << '\n'
      << seq << ",Overruns," << h.overruns << '\n'
      << seq << ",BusOffCount,0\n";
}

void expect_cells(std::ofstream& cel, unsigned seq, const TravLayer& layer,
                  const rx::RegionHeader& rh, const RegionGeometry& g) {
  for (std::int32_t j = 0; j < g.ny; ++j) {
    for (std::int32_t i = 0; i < g.nx; ++i) {
      cel << seq << ',' << j * g.nx + i << ','
          << int{expected_code(layer, rh, static_cast<std::uint32_t>(i),
                               static_cast<std::uint32_t>(j), 0.8)}
          << '\n';
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: cancost_dbc_fixture OUT_DIR classic|fd\n");
    return 2;
  }
  const std::string dir = argv[1];
  const bool fd = std::string(argv[2]) == "fd";
  write_layout(dir + "/layout.csv", fd);
  std::ofstream(dir + "/capacity.txt") << kMaxRegionCells << '\n';

  CanOutputConfig cfg;
  cfg.fd = fd;
  cfg.roi_behind_m = 1.2;
  std::mt19937 rng(42);
  const TravLayer layer = random_layer(rng, 150, 150, CellIndex{-75, -75}, 0.4);
  hal::AtomicFileSink log(dir + "/frames.log");
  if (!log.is_open()) {
    std::fprintf(stderr, "frames.log: %s\n", log.error().c_str());
    return 1;
  }
  hal::CandumpLogPort port(log, "vcan0", cfg.bit_rate, cfg.data_bit_rate);
  hal::CostTransmitter tx;
  if (const char* why = tx.init(cfg, port)) {
    std::fprintf(stderr, "init: %s\n", why);
    return 1;
  }
  std::ofstream hdr(dir + "/expected_header.csv");
  std::ofstream cel(dir + "/expected_cells.csv");
  std::ofstream sta(dir + "/expected_status.csv");
  hdr.precision(17);
  OutputHealth h = healthy();
  h.deadline_misses = 300;  // 300 mod 256 = 44 on the wire
  h.overruns = 7;
  for (int cycle = 1; cycle <= 8; ++cycle) {
    h.ins = cycle == 3 ? InsHealth::stale : InsHealth::ok;  // one stale cycle
    const double yaw = 0.7 + 0.4 * cycle;
    const double vx = 1.5 * cycle - 3.0;
    const double vy = -0.8 * cycle + 2.0;
    const TimeNs stamp = 5'000'000'000LL + static_cast<TimeNs>(cycle) * 100 * kNsPerMs;
    LayerSnapshot ls(layer, 0.8, vx, vy, yaw, stamp);
    tx.job(&ls.snap, h, stamp, stamp);
    const unsigned seq = tx.last_plan().seq;
    const rx::RegionHeader rh = expect_header(hdr, seq, cfg, yaw, vx, vy, stamp);
    expect_status(sta, seq, h);
    expect_cells(cel, seq, layer, rh, region_geometry(cfg));
    // Drain the cycle (one slice per cycle by default: the job sent it all).
    if (tx.counters().cycles_completed != static_cast<std::uint64_t>(cycle)) {
      std::fprintf(stderr, "cycle %d did not complete\n", cycle);
      return 1;
    }
  }
  if (!log.commit()) {
    std::fprintf(stderr, "frames.log: %s\n", log.error().c_str());
    return 1;
  }
  std::printf("frames %zu cells/frame %u blocks %u\n", port.lines(), cells_per_frame(cfg),
              tx.encoder().block_count());
  return 0;
}
