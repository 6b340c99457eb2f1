// terrastat simulate: write the point/pose sequence of a simulated drive.
#include <cstdio>
#include <numbers>
#include <optional>
#include <span>

#include "core/common/byte_io.hpp"
#include "hal/storage/write_file.hpp"
#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/encoder.hpp"

#include "tools/sim/drive.hpp"
#include "tools/sim/wire_writer.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/report.hpp"

namespace {

namespace cli = terrastat::cli;

// The sequence encoder writes to a ByteSink; an OutputFile handles regular files (temporary
// + rename) and devices (/dev/null, /dev/full, pipes: direct, every write checked) alike.
class OutputSink final : public terrastat::ByteSink {
 public:
  explicit OutputSink(cli::OutputFile& file) : file_(file) {}
  bool write(std::span<const std::byte> data) noexcept override {
    file_.write(data);
    return file_.ok();
  }

 private:
  cli::OutputFile& file_;
};

constexpr const char* kHelp =
    "usage: terrastat simulate --out FILE.tsq [--length M] [--attitude-sigma-deg D] [--seed N]\n"
    "       [--json] [--quiet]\n"
    "Drives a simulated VLP-16 through the demo scene (obstacles, ditch, kerb, wall) and\n"
    "writes each sector's returns with the true pose and the pose a noisy INS reports.\n"
    "  --length M               drive length, 0 < M <= 1000 (default 40)\n"
    "  --attitude-sigma-deg D   INS attitude noise (1 sigma), 0..10 degrees (default 0.5)\n"
    "  --seed N                 random seed, 0..2^53 (default 2013)\n"
    "       terrastat simulate --pcap FILE.pcap --ins FILE.bin [--length M] ...\n"
    "writes the drive as a VLP-16 capture and a NovAtel INSPVAX stream instead (terrastatd).\n"
    "  --sensor vlp16|hdl64e    the lidar of the capture (default vlp16); hdl64e: the\n"
    "                           simulated unit's calibration (hal/velodyne/encoder.hpp)\n"
    "  --return strongest|last|dual   HDL-64E return mode (default strongest; dual: 2.2 M\n"
    "                           returns/s, a second echo past edges)\n"
    "  --calibration-out FILE.yaml   also write the calibration the capture was encoded\n"
    "                           with, for terrastatd's [lidar] calibration (the HDL-64E has\n"
    "                           no built-in table)\n"
    "The file is written to a temporary file and renamed when complete.\n"
    "Exit 0 success, 1 failed write, 2 usage error.\n";

// --pcap/--ins: the same drive in the sensors' wire formats (tools/sim/wire_writer.hpp).
int write_wire(const terrastat::sim::DriveConfig& cfg, const terrastat::sim::WireConfig& lidar,
               const std::string& pcap, const std::string& ins, const std::string& calibration,
               cli::Report& r) {
  namespace hv = terrastat::hal::velodyne;
  if (!calibration.empty()) {
    // Written first (small): a destination that cannot be written fails before the drive.
    const auto table = lidar.lidar_model == hv::Model::kHdl64e
                           ? std::optional<hv::Calibration>(hv::simulated_hdl64e_calibration())
                           : hv::default_calibration(lidar.lidar_model);
    const std::string text = hv::calibration_yaml_text(*table);
    const std::string err = terrastat::hal::write_file_atomic(
        calibration, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
    if (!err.empty()) {
      return r.fail(cli::kFailed, "--calibration-out: %s", err.c_str());
    }
  }
  terrastat::sim::WireConfig w = lidar;
  w.drive = cfg;
  w.progress = true;
  const auto res = terrastat::sim::write_wire_drive(terrastat::sim::Scene::demo(), w, pcap, ins);
  if (!res.error.empty()) {
    return r.fail(cli::kFailed, "%s", res.error.c_str());
  }
  r.say(
      "simulate: %.1f s, %llu lidar packets (%llu returns, %llu second echoes), %llu position "
      "packets -> %s; "
      "%llu INSPVAX -> %s\n",
      res.duration_s, static_cast<unsigned long long>(res.data_packets),
      static_cast<unsigned long long>(res.returns),
      static_cast<unsigned long long>(res.second_echoes),
      static_cast<unsigned long long>(res.position_packets), pcap.c_str(),
      static_cast<unsigned long long>(res.ins_logs), ins.c_str());
  r.field("data_packets", res.data_packets);
  r.field("returns", res.returns);
  r.field("second_echoes", res.second_echoes);
  r.field("ins_logs", res.ins_logs);
  return cli::kOk;
}

// --sensor / --return: the lidar of a wire drive.
terrastat::sim::WireConfig lidar_options(cli::Args& a) {
  namespace hv = terrastat::hal::velodyne;
  terrastat::sim::WireConfig lidar;
  const std::string sensor = a.value_or("--sensor", "vlp16");
  const std::string ret = a.value_or("--return", "strongest");
  if (sensor == "hdl64e") {
    lidar.lidar_model = hv::Model::kHdl64e;
  } else if (a.ok() && sensor != "vlp16") {
    a.error("option --sensor must be vlp16 or hdl64e, got " + sensor);
  }
  if (ret == "last" || ret == "dual") {
    lidar.lidar_return = ret == "last" ? hv::ReturnMode::kLast : hv::ReturnMode::kDual;
  } else if (a.ok() && ret != "strongest") {
    a.error("option --return must be strongest, last or dual, got " + ret);
  }
  if (a.ok() && lidar.lidar_model == hv::Model::kVlp16 &&
      lidar.lidar_return != hv::ReturnMode::kStrongest) {
    a.error("option --return last|dual needs --sensor hdl64e");
  }
  return lidar;
}

int run(cli::Args& a, cli::Report& r) {
  terrastat::sim::DriveConfig cfg;
  cfg.length_m = a.number_or("--length", cfg.length_m);
  if (a.ok() && !(cfg.length_m > 0.0 && cfg.length_m <= 1000.0)) {
    a.error("option --length must be in (0, 1000] metres, got " + *a.value("--length"));
  }
  cfg.ins_attitude_sigma_rad =
      a.number_in("--attitude-sigma-deg", 0.5, 0.0, 10.0) * std::numbers::pi / 180.0;
  cfg.seed = static_cast<std::uint64_t>(a.integer_in("--seed", 2013, 0, 1LL << 53));
  const auto out = a.value("--out");
  const auto pcap = a.value("--pcap");
  const auto ins = a.value("--ins");
  const bool wire = pcap || ins;
  const terrastat::sim::WireConfig lidar = lidar_options(a);
  if (a.ok() && !wire &&
      (a.value("--sensor") || a.value("--return") || a.value("--calibration-out"))) {
    a.error("options --sensor, --return and --calibration-out go with --pcap/--ins");
  }
  if (a.ok() && wire && (!pcap || !ins || out)) {
    a.error("options --pcap and --ins go together, without --out");
  } else if (a.ok() && !wire && !out) {
    a.error("option --out FILE is required (or --pcap FILE --ins FILE)");
  }
  if (!a.ok()) {
    return r.usage("%s", a.error().c_str());
  }
  if (!a.positional().empty()) {
    return r.usage("unexpected argument '%s'", a.positional()[0].c_str());
  }
  if (wire) {
    return write_wire(cfg, lidar, *pcap, *ins, a.value_or("--calibration-out", ""), r);
  }
  // Opened before a possibly long simulation: an unwritable destination fails at once.
  cli::OutputFile file(*out);
  if (!file.ok()) {
    return r.fail(cli::kFailed, "--out: %s", file.error().c_str());
  }
  terrastat::sim::Sequence seq;
  {
    const cli::Activity busy(r, "simulate: driving");
    seq = terrastat::sim::simulate_drive(terrastat::sim::Scene::demo(),
                                         terrastat::sim::LidarModel::vlp16(), cfg);
  }
  std::size_t points = 0;
  for (const auto& b : seq.batches) {
    points += b.points.size();
  }
  OutputSink sink(file);
  if (!terrastat::sim::encode_sequence(seq, sink) || !file.commit().empty()) {
    return r.fail(cli::kFailed, "%s",
                  file.ok() ? "a batch is too large to encode" : file.error().c_str());
  }
  r.say("simulate: %zu batches, %zu returns, %.1f m drive -> %s\n", seq.batches.size(), points,
        cfg.length_m, out->c_str());
  r.field("batches", static_cast<std::uint64_t>(seq.batches.size()));
  r.field("returns", static_cast<std::uint64_t>(points));
  r.field("length_m", cfg.length_m);
  r.field("out", *out);
  return cli::kOk;
}

int run_simulate(std::span<const std::string_view> argv) {
  cli::Args a(argv,
              {"--out", "--length", "--attitude-sigma-deg", "--seed", "--pcap", "--ins", "--sensor",
               "--return", "--calibration-out"},
              {});
  cli::Report r("simulate", a.json(), a.quiet());
  if (a.help()) {
    std::fputs(kHelp, stdout);
    return cli::kOk;
  }
  return r.finish(run(a, r));
}

}  // namespace

TERRASTAT_COMMAND(simulate, "write a simulated drive as a point/pose sequence (.tsq)", run_simulate)
