#include "hal/replay/replay_feed.hpp"

#include <cstdio>
#include <limits>

#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "hal/ins/time_base.hpp"
#include "hal/velodyne/pcap_reader.hpp"

namespace terrastat::hal::replay {

namespace {

bool read_file(const std::string& path, std::size_t max_bytes, std::vector<std::byte>& out,
               std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    *error = "cannot open " + path;
    return false;
  }
  std::byte buf[65536];
  bool ok = true;
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    if (out.size() + n > max_bytes) {
      *error = path + " is larger than the replay limit";
      ok = false;
      break;
    }
    out.insert(out.end(), buf, buf + n);
    if (n < sizeof buf) {
      if (std::ferror(f) != 0) {
        *error = "reading " + path + " failed";
        ok = false;
      }
      break;
    }
  }
  (void)std::fclose(f);
  return ok;
}

}  // namespace

bool ReplayFeed::load(const std::string& pcap_path, const std::string& ins_path,
                      std::size_t max_bytes, std::string* error) {
  if (!load_capture(pcap_path, max_bytes, error) || !load_ins(ins_path, max_bytes, error)) {
    return false;
  }
  counters_.bytes = payload_.size() + ins_bytes_.size();
  return true;
}

bool ReplayFeed::load_capture(const std::string& pcap_path, std::size_t max_bytes,
                              std::string* error) {
  velodyne::PcapReader reader;
  if (!reader.open(pcap_path, error)) {
    return false;
  }
  velodyne::UdpDatagram d;
  TimeNs last = std::numeric_limits<TimeNs>::min();
  while (reader.next(d)) {
    if (payload_.size() + d.payload.size() > max_bytes ||
        payload_.size() + d.payload.size() > std::numeric_limits<std::uint32_t>::max()) {
      *error = pcap_path + " is larger than the replay limit";
      return false;
    }
    // A capture is in arrival order; a record stamped earlier than its predecessor is
    // taken at its predecessor's time, so the cursor never skips it.
    const TimeNs t = d.capture_time_ns < last ? last : d.capture_time_ns;
    last = t;
    datagrams_.push_back(Datagram{t, static_cast<std::uint32_t>(payload_.size()),
                                  static_cast<std::uint16_t>(d.payload.size()), d.dst_port});
    payload_.insert(payload_.end(), d.payload.begin(), d.payload.end());
  }
  if (!reader.error().empty()) {
    *error = pcap_path + ": " + reader.error();
    return false;
  }
  if (datagrams_.empty()) {
    *error = pcap_path + ": no UDP datagrams";
    return false;
  }
  counters_.datagrams = datagrams_.size();
  return true;
}

bool ReplayFeed::load_ins(const std::string& ins_path, std::size_t max_bytes, std::string* error) {
  if (!read_file(ins_path, max_bytes, ins_bytes_, error)) {
    return false;
  }
  if (ins_bytes_.size() > std::numeric_limits<std::uint32_t>::max()) {
    *error = ins_path + " is larger than the replay limit";
    return false;
  }
  // Cut the stream at frame ends; each cut carries the time of the frame that ends it.
  // Bytes the framer skips (garbage, CRC errors) travel with the next frame, so the INS
  // task sees the stream exactly as it was recorded.
  novatel::Framer framer;
  std::span<const std::byte> rest(ins_bytes_);
  std::size_t taken = 0;
  std::uint32_t begin = 0;
  TimeNs last_ins = std::numeric_limits<TimeNs>::min();
  novatel::Frame frame;
  novatel::Message msg;
  while (!rest.empty()) {
    const std::size_t n = framer.write(rest);
    rest = rest.subspan(n);
    taken += n;
    while (framer.next(frame)) {
      std::optional<TimeNs> t;
      if (novatel::decode(frame, msg) == novatel::DecodeResult::kOk) {
        t = ins::gps_time_from_ms(msg.header.week, msg.header.ms_of_week);
      }
      if (!t) {
        ++counters_.ins_untimed;
        continue;
      }
      // The frame ends where the framer has consumed up to: bytes still buffered belong
      // to later frames.
      const auto end = static_cast<std::uint32_t>(taken - framer.buffered());
      const TimeNs tt = *t < last_ins ? last_ins : *t;
      last_ins = tt;
      ins_.push_back(InsFrameRef{tt, begin, end});
      begin = end;
      ++counters_.ins_frames;
    }
    if (n == 0) {
      break;
    }
  }
  if (begin < ins_bytes_.size() && !ins_.empty()) {
    ins_.back().end = static_cast<std::uint32_t>(ins_bytes_.size());  // trailing bytes
  }
  if (ins_.empty()) {
    *error = ins_path + ": no timed NovAtel logs";
    return false;
  }
  return true;
}

}  // namespace terrastat::hal::replay
