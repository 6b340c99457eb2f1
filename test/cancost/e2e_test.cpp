// E2E CRCs against the catalogued check values and the AUTOSAR vectors of
// ../shared/design/protocols.md §5; signal packing; quantisation codes; bits on the wire.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "core/cancost/bus_time.hpp"
#include "core/cancost/quantise.hpp"
#include "core/cancost/wire/bits.hpp"
#include "core/cancost/wire/e2e.hpp"

using namespace terrastat::cancost;  // NOLINT(google-build-using-namespace)

TEST_CASE("CRC-8 SAE J1850 and CRC-16 CCITT-FALSE check values", "[cancost][e2e]") {
  const auto* check = reinterpret_cast<const std::uint8_t*>("123456789");
  CHECK(crc8_sae_j1850(check, 9) == 0x4B);
  CHECK(crc16_ccitt_false(check, 9) == 0x29B1);
}

TEST_CASE("Profile 01 matches the AUTOSAR vectors (data id 0x123, mode BOTH)", "[cancost][e2e]") {
  std::uint8_t f[8] = {};
  p01_protect(f, 8, 0x123, 0);
  CHECK(f[0] == 0xCC);
  CHECK(f[1] == 0x00);
  p01_protect(f, 8, 0x123, 1);
  CHECK(f[0] == 0x91);
  CHECK(f[1] == 0x01);
  CHECK(p01_check(f, 8, 0x123));
  // Negative controls: another data id, a flipped payload bit, counter 15.
  CHECK_FALSE(p01_check(f, 8, 0x124));
  f[5] ^= 0x10;
  CHECK_FALSE(p01_check(f, 8, 0x123));
  f[5] ^= 0x10;
  f[1] = 0x0F;
  f[0] = crc8_p01(f, 8, 0x123);
  CHECK_FALSE(p01_check(f, 8, 0x123));
}

TEST_CASE("Profile 05 style CRC matches the vector (00 00 11 22, id 321 -> 12201)",
          "[cancost][e2e]") {
  std::uint8_t f[4] = {0x00, 0x00, 0x11, 0x22};
  CHECK(crc16_p05(f, 4, 321) == 12201);
  p05_protect(f, 4, 321, 0x11);
  CHECK(f[0] == (12201 & 0xFF));
  CHECK(f[1] == (12201 >> 8));
  CHECK(p05_check(f, 4, 321));
  f[3] ^= 1;
  CHECK_FALSE(p05_check(f, 4, 321));
}

TEST_CASE("Intel signals pack and unpack at any offset", "[cancost][bits]") {
  std::mt19937 rng(7);
  for (int n = 0; n < 2000; ++n) {
    std::uint8_t buf[64] = {};
    std::uniform_int_distribution<unsigned> len_d(1, 32);
    const unsigned len = len_d(rng);
    std::uniform_int_distribution<unsigned> start_d(0, 512 - len);
    const unsigned start = start_d(rng);
    const std::uint32_t v =
        static_cast<std::uint32_t>(rng()) & (len == 32 ? ~0U : (1U << len) - 1U);
    put_bits(buf, start, len, v);
    REQUIRE(get_bits(buf, start, len) == v);
    unsigned ones = 0;
    for (std::uint8_t b : buf) {
      ones += static_cast<unsigned>(__builtin_popcount(b));
    }
    REQUIRE(ones == static_cast<unsigned>(__builtin_popcount(v)));  // nothing outside the field
  }
  // DBC @1 numbering by hand: 12 bits at 12 put 0xABC as byte1 high nibble C, byte2 AB.
  std::uint8_t b[8] = {};
  put_bits(b, 12, 12, 0xABC);
  CHECK(b[1] == 0xC0);
  CHECK(b[2] == 0xAB);
  CHECK(sign_extend(0xFFFFFFFFU, 32) == -1);
  CHECK(sign_extend(0x800U, 12) == -2048);
}

TEST_CASE("quantisation: unknown and lethal are distinct codes, unknown never 0", "[cancost]") {
  const CodeScale s = code_scale(14, 0.8);
  bool bad = false;
  CHECK(quantise(CellClass::unknown, 0.0F, s, bad) == kCodeUnknown);
  CHECK(kCodeUnknown != 0);
  CHECK(quantise(CellClass::lethal, 0.0F, s, bad) == kCodeLethal);
  CHECK(quantise(CellClass::cost, 0.0F, s, bad) == 0);
  CHECK(quantise(CellClass::cost, 0.7999F, s, bad) == 13);
  CHECK(quantise(CellClass::cost, 0.8F, s, bad) == kCodeLethal);
  CHECK(quantise(CellClass::cost, std::numeric_limits<float>::quiet_NaN(), s, bad) == kCodeUnknown);
  CHECK(bad);
  CHECK(quantise(CellClass::cost, -0.1F, s, bad) == kCodeUnknown);
  CHECK(bad);
  // Every bin's centre quantises back into its own bin.
  for (std::uint8_t q = 0; q < s.levels; ++q) {
    CHECK(quantise(CellClass::cost, static_cast<float>(code_to_cost(q, s)), s, bad) == q);
  }
  CHECK(code_to_cost(kCodeUnknown, s) < 0.0);
  CHECK(code_to_cost(kCodeLethal, s) == 1.0);
}

TEST_CASE("worst-case bits: the published 135 / 160 for 8 bytes, and exact counts below them",
          "[cancost][bus]") {
  // Davis, Burns, Bril, Lukkien (2007): 135 bits (11-bit) and 160 bits (29-bit) for 8 bytes.
  CHECK(classic_worst_bits(8, false) == 135);
  CHECK(classic_worst_bits(8, true) == 160);
  CHECK(classic_worst_bits(0, false) == 55);
  // Hand-worked: identifier 0, no data: 34 zero bits (SOF..DLC and a zero CRC). A stuff bit
  // (recessive) follows every fifth zero and does not join the next run of zeros, so 6 stuff
  // bits: 34 + 6 + 13 = 53. (The worst case needs runs of four that each stuff bit extends.)
  WireFrame z;
  CHECK(classic_exact_bits(z) == 53);
  std::mt19937 rng(3);
  for (int n = 0; n < 5000; ++n) {
    WireFrame f;
    f.extended = (n & 1) != 0;
    f.id = static_cast<std::uint32_t>(rng()) & (f.extended ? 0x1FFFFFFFU : 0x7FFU);
    f.len = static_cast<std::uint8_t>(rng() % 9);
    for (auto& b : f.data) {
      b = static_cast<std::uint8_t>((n % 3) == 0 ? 0 : rng());
    }
    const std::uint32_t exact = classic_exact_bits(f);
    REQUIRE(exact <= classic_worst_bits(f.len, f.extended));
    REQUIRE(exact >= (f.extended ? 54U : 34U) + 8U * f.len + 13U);  // no stuff bit at all
  }
  // FD 64 bytes, 11-bit id, BRS: 17 + 4 + 13 = 34 nominal bits; 517 + 130 + 4 + 21 + 7 = 679
  // data bits.
  const WireBits fd = fd_worst_bits(64, false);
  CHECK(fd.nominal == 34);
  CHECK(fd.data == 679);
  CHECK(bus_time_ns(fd, BusRates{500'000, 2'000'000}) == 68'000 + 339'500);
}
