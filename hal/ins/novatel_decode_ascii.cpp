// ASCII logs: "NAMEA,port,seq,idle,time status,week,seconds,rx status,reserved,sw;body" for
// '#' frames and "NAMEA,week,seconds;body" for '%' (short) frames; body fields comma
// separated in the binary order. Parsing uses std::from_chars: no locale, no allocation.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <system_error>

#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_protocol.hpp"

namespace terrastat::hal::novatel {
namespace {

// string_view::substr may throw; these cannot, which keeps the decoders noexcept.
std::string_view head(std::string_view s, std::size_t n) noexcept {
  return {s.data(), std::min(n, s.size())};
}
std::string_view tail(std::string_view s, std::size_t from) noexcept {
  return from >= s.size() ? std::string_view{} : std::string_view{s.data() + from, s.size() - from};
}

class Fields {
 public:
  explicit Fields(std::string_view text) noexcept : rest_(text) {}

  std::optional<std::string_view> next() noexcept {
    if (done_) {
      return std::nullopt;
    }
    const auto comma = rest_.find(',');
    std::string_view field = head(rest_, comma);
    if (comma == std::string_view::npos) {
      done_ = true;
    } else {
      rest_.remove_prefix(comma + 1);
    }
    return field;
  }

  template <typename T>
  bool number(T& out, int base = 10) noexcept {
    const auto f = next();
    if (!f || f->empty()) {
      return false;
    }
    std::from_chars_result r{};
    if constexpr (std::is_floating_point_v<T>) {
      r = std::from_chars(f->data(), f->data() + f->size(), out);
    } else {
      r = std::from_chars(f->data(), f->data() + f->size(), out, base);
    }
    return r.ec == std::errc{} && r.ptr == f->data() + f->size();
  }

  template <typename T, typename Lookup>
  bool named(T& out, Lookup lookup) noexcept {
    const auto f = next();
    if (!f) {
      return false;
    }
    const auto v = lookup(*f);
    if (!v) {
      return false;
    }
    out = *v;
    return true;
  }

  bool skip(int n) noexcept {
    for (int i = 0; i < n; ++i) {
      if (!next()) {
        return false;
      }
    }
    return true;
  }

 private:
  std::string_view rest_;
  bool done_ = false;
};

bool seconds_to_ms(double seconds, std::uint32_t& ms) noexcept {
  if (!(seconds >= 0.0 && seconds < 604800.0)) {
    return false;
  }
  ms = static_cast<std::uint32_t>(std::llround(seconds * 1000.0));
  return true;
}

bool parse_header(std::string_view text, bool is_short, Header& h) noexcept {
  Fields f(text);
  const auto name = f.next();
  if (!name || name->size() < 2 || name->back() != 'A') {
    return false;
  }
  const auto id = message_id_from_name(head(*name, name->size() - 1));
  h.message_id = id.value_or(0);
  h.ascii = true;
  h.short_header = is_short;
  double seconds = 0.0;
  if (is_short) {
    return f.number(h.week) && f.number(seconds) && seconds_to_ms(seconds, h.ms_of_week);
  }
  return f.skip(1) && f.number(h.sequence) && f.skip(1) &&
         f.named(h.time_status, time_status_from_name) && f.number(h.week) && f.number(seconds) &&
         seconds_to_ms(seconds, h.ms_of_week) && f.number(h.receiver_status, 16);
}

bool parse_sigmas(Fields& f, std::array<float, 9>& sigma) noexcept {
  for (float& s : sigma) {
    if (!f.number(s)) {
      return false;
    }
  }
  return true;
}

bool parse_pva_tail(Fields& f, InsPva& p) noexcept {
  return f.number(p.north_mps) && f.number(p.east_mps) && f.number(p.up_mps) &&
         f.number(p.roll_deg) && f.number(p.pitch_deg) && f.number(p.azimuth_deg);
}

bool parse_inspva(Fields& f, InsPva& p) noexcept {
  return f.number(p.week) && f.number(p.seconds) && f.number(p.latitude_deg) &&
         f.number(p.longitude_deg) && f.number(p.height_m) && parse_pva_tail(f, p) &&
         f.named(p.ins_status, ins_status_from_name);
}

bool parse_inspvax(Fields& f, const Header& h, InsPva& p) noexcept {
  p.week = h.week;
  p.seconds = static_cast<double>(h.ms_of_week) * 1e-3;
  p.has_sigma = true;
  return f.named(p.ins_status, ins_status_from_name) &&
         f.named(p.position_type, position_type_from_name) && f.number(p.latitude_deg) &&
         f.number(p.longitude_deg) && f.number(p.height_m) && f.number(p.undulation_m) &&
         parse_pva_tail(f, p) && parse_sigmas(f, p.sigma) && f.number(p.extended_status, 16) &&
         f.number(p.time_since_update_s);
}

bool parse_insstdev(Fields& f, InsStdev& s) noexcept {
  return parse_sigmas(f, s.sigma) && f.number(s.extended_status, 16) &&
         f.number(s.time_since_update_s);
}

bool parse_inscov(Fields& f, InsCov& c) noexcept {
  if (!f.number(c.week) || !f.number(c.seconds)) {
    return false;
  }
  for (auto* m : {&c.position, &c.attitude, &c.velocity}) {
    for (double& v : *m) {
      if (!f.number(v)) {
        return false;
      }
    }
  }
  return true;
}

// CORRIMUS has no time field: count, the six increments, two reserved words; the time
// is the header's. CORRIMUDATA starts with week and seconds.
bool parse_corrimu(Fields& f, bool short_form, const Header& h, CorrImu& c) noexcept {
  bool ok = false;
  if (short_form) {
    ok = f.number(c.imu_data_count);
    c.week = h.week;
    c.seconds = static_cast<double>(h.ms_of_week) * 1e-3;
  } else {
    ok = f.number(c.week) && f.number(c.seconds);
  }
  return ok && f.number(c.pitch_rate) && f.number(c.roll_rate) && f.number(c.yaw_rate) &&
         f.number(c.lateral_acc) && f.number(c.longitudinal_acc) && f.number(c.vertical_acc);
}

bool parse_bestpos(Fields& f, BestPos& p) noexcept {
  const bool ok = f.named(p.solution_status, solution_status_from_name) &&
                  f.named(p.position_type, position_type_from_name) && f.number(p.latitude_deg) &&
                  f.number(p.longitude_deg) && f.number(p.height_m) && f.number(p.undulation_m);
  const auto datum = f.next();
  if (!ok || !datum) {
    return false;
  }
  p.datum = *datum == "WGS84" ? 61U : 0U;
  return f.number(p.sigma[0]) && f.number(p.sigma[1]) && f.number(p.sigma[2]) && f.skip(1) &&
         f.number(p.diff_age_s) && f.number(p.solution_age_s) && f.number(p.satellites_tracked) &&
         f.number(p.satellites_used);
}

template <typename T, typename Parse>
DecodeResult fill(Message& out, Parse parse) noexcept {
  T value{};
  if (!parse(value)) {
    return DecodeResult::kBadField;
  }
  out.body = Body{value};
  return DecodeResult::kOk;
}

DecodeResult decode_ascii_body(Fields& f, Message& out) noexcept {
  const Header& h = out.header;
  switch (static_cast<MessageId>(h.message_id)) {
    case MessageId::kInsPva:
    case MessageId::kInsPvaS:
      return fill<InsPva>(out, [&](InsPva& p) { return parse_inspva(f, p); });
    case MessageId::kInsPvaX:
      return fill<InsPva>(out, [&](InsPva& p) { return parse_inspvax(f, h, p); });
    case MessageId::kInsStdev:
      return fill<InsStdev>(out, [&](InsStdev& s) { return parse_insstdev(f, s); });
    case MessageId::kInsCov:
      return fill<InsCov>(out, [&](InsCov& c) { return parse_inscov(f, c); });
    case MessageId::kCorrImuData:
    case MessageId::kCorrImuS:
      return fill<CorrImu>(out, [&](CorrImu& c) {
        return parse_corrimu(f, h.message_id == static_cast<std::uint16_t>(MessageId::kCorrImuS), h,
                             c);
      });
    case MessageId::kBestPos:
      return fill<BestPos>(out, [&](BestPos& p) { return parse_bestpos(f, p); });
    default:
      return DecodeResult::kUnknownMessage;
  }
}

}  // namespace

DecodeResult decode_ascii(const Frame& frame, Message& out) noexcept {
  const auto semi = frame.text.find(';');
  if (semi == std::string_view::npos) {
    return DecodeResult::kBadField;
  }
  Header h;
  if (!parse_header(head(frame.text, semi), frame.format == FrameFormat::kAsciiShort, h)) {
    return DecodeResult::kBadField;
  }
  if (h.message_id == 0) {
    return DecodeResult::kUnknownMessage;
  }
  out.header = h;
  Fields body(tail(frame.text, semi + 1));
  return decode_ascii_body(body, out);
}

}  // namespace terrastat::hal::novatel
