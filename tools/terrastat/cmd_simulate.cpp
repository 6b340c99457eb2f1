// terrastat simulate: write the point/pose sequence of a simulated drive.
#include <cstdio>

#include "tools/sim/drive.hpp"
#include "tools/sim/wire_writer.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"

namespace {

// --pcap/--ins: the same drive in the sensors' wire formats (tools/sim/wire_writer.hpp).
int write_wire(const terrastat::sim::DriveConfig& cfg, const std::string& pcap,
               const std::string& ins) {
  terrastat::sim::WireConfig w;
  w.drive = cfg;
  w.progress = true;
  const auto r = terrastat::sim::write_wire_drive(terrastat::sim::Scene::demo(), w, pcap, ins);
  if (!r.error.empty()) {
    std::fprintf(stderr, "simulate: %s\n", r.error.c_str());
    return 1;
  }
  std::printf(
      "simulate: %.1f s, %llu lidar packets (%llu returns), %llu position packets -> %s; "
      "%llu INSPVAX -> %s\n",
      r.duration_s, static_cast<unsigned long long>(r.data_packets),
      static_cast<unsigned long long>(r.returns),
      static_cast<unsigned long long>(r.position_packets), pcap.c_str(),
      static_cast<unsigned long long>(r.ins_logs), ins.c_str());
  return 0;
}

int run_simulate(std::span<const std::string_view> argv) {
  terrastat::cli::Args a(
      argv, {"--out", "--length", "--attitude-sigma-deg", "--seed", "--pcap", "--ins"}, {"--help"});
  if (a.flag("--help")) {
    std::puts(
        "usage: terrastat simulate --out FILE.tsq [--length M] [--attitude-sigma-deg D] [--seed "
        "N]\n"
        "Drives a simulated VLP-16 through the demo scene (obstacles, ditch, kerb, wall) and\n"
        "writes each sector's returns with the true pose and the pose a noisy INS reports.\n"
        "       terrastat simulate --pcap FILE.pcap --ins FILE.bin [--length M] ...\n"
        "writes the drive as a VLP-16 capture and a NovAtel INSPVAX stream instead (terrastatd).");
    return 0;
  }
  terrastat::sim::DriveConfig cfg;
  cfg.length_m = a.number_or("--length", cfg.length_m);
  cfg.ins_attitude_sigma_rad =
      a.number_or("--attitude-sigma-deg", 0.5) * 3.14159265358979323846 / 180.0;
  cfg.seed = static_cast<std::uint64_t>(a.number_or("--seed", 2013));
  const auto out = a.value("--out");
  if (a.ok() && (a.value("--pcap") || a.value("--ins"))) {
    if (!a.value("--pcap") || !a.value("--ins") || out || !(cfg.length_m > 0.0) ||
        cfg.length_m > 1000.0) {
      std::fprintf(stderr,
                   "simulate: --pcap and --ins go together, without --out; 0 < --length <= 1000\n");
      return 2;
    }
    return write_wire(cfg, std::string(*a.value("--pcap")), std::string(*a.value("--ins")));
  }
  if (!a.ok() || !out || !(cfg.length_m > 0.0) || cfg.length_m > 1000.0) {
    std::fprintf(stderr, "simulate: %s\n",
                 a.ok() ? "--out FILE is required; 0 < --length <= 1000" : a.error().c_str());
    return 2;
  }
  const auto seq = terrastat::sim::simulate_drive(terrastat::sim::Scene::demo(),
                                                  terrastat::sim::LidarModel::vlp16(), cfg);
  std::size_t points = 0;
  for (const auto& b : seq.batches) {
    points += b.points.size();
  }
  if (const auto err = terrastat::sim::write_sequence(seq, *out); !err.empty()) {
    std::fprintf(stderr, "simulate: %s\n", err.c_str());
    return 1;
  }
  std::printf("simulate: %zu batches, %zu returns, %.1f m drive -> %s\n", seq.batches.size(),
              points, cfg.length_m, out->c_str());
  return 0;
}

}  // namespace

TERRASTAT_COMMAND(simulate, "write a simulated drive as a point/pose sequence (.tsq)", run_simulate)
