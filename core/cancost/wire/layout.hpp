#pragma once
// The cost-cell frame layouts: identifiers, E2E data ids, signal positions and cell codes.
// This header mirrors core/cancost/terrastat_cost.dbc, which is the single source of truth;
// test/cancost/dbc_test checks every position here against the DBC through canmatrix.
// Freestanding (no allocation, no exceptions): shared by the encoder and the receiver.
//
// Bit positions are for classic frames (8 bytes, E2E Profile 01 in bits 0..11). An FD frame
// carries the same signals 16 bits later (Profile 05 header in bits 0..23, bits 24..27
// reserved zero), so fd_bit(b) = b + 16 for every signal at b >= 12.
#include <cstddef>
#include <cstdint>

namespace terrastat::cancost {

// Message kinds; identifier = base + kind (classic) or base + 8 + kind (FD). Lower
// identifiers win arbitration, so the order is the priority: status > header > cells, and
// the commit never overtakes the cells it closes on a controller with several mailboxes.
enum class MessageKind : std::uint8_t { status = 0, header = 1, cells = 2, commit = 3 };
inline constexpr std::uint32_t kKindCount = 4;
inline constexpr std::uint32_t kFdIdOffset = 8;
inline constexpr std::uint32_t kDefaultBaseId = 0x600;

// E2E data id of each kind (the same for classic and FD: the identifier already differs).
constexpr std::uint16_t data_id(MessageKind k) noexcept {
  return static_cast<std::uint16_t>(0x5400U + static_cast<std::uint16_t>(k));
}

inline constexpr unsigned kFdShift = 16;
constexpr unsigned fd_bit(unsigned classic_bit) noexcept { return classic_bit + kFdShift; }

inline constexpr std::uint8_t kClassicLen = 8;
inline constexpr std::uint8_t kFdControlLen = 12;  // status, header, commit
inline constexpr std::uint8_t kFdCellsLen = 64;

// One signal: start bit (classic), length, signedness.
struct Field {
  unsigned start;
  unsigned len;
  bool is_signed;
};

namespace status {
inline constexpr Field kOutputState{12, 4, false};
inline constexpr Field kReasons{16, 16, false};
inline constexpr Field kSeq{32, 8, false};
inline constexpr Field kDeadlineMisses{40, 8, false};
inline constexpr Field kOverruns{48, 8, false};
inline constexpr Field kBusOffCount{56, 4, false};
inline constexpr Field kLinkDownCount{60, 4, false};
}  // namespace status

// Output states, most severe last (docs/can-protocol.md §Status).
enum class OutputState : std::uint8_t { valid = 0, stale = 1, invalid = 2, inhibited = 3 };

// Reason bits of status.Reasons.
enum Reason : std::uint16_t {
  kReasonInsStale = 1U << 0U,
  kReasonInsBad = 1U << 1U,
  kReasonLidarStale = 1U << 2U,
  kReasonTimeUnsynced = 1U << 3U,
  kReasonMapInvalid = 1U << 4U,
  kReasonDeadlineMiss = 1U << 5U,  // a task missed a deadline since the last status frame
  kReasonOverrun = 1U << 6U,       // a job overran its budget since the last status frame
  kReasonInhibit = 1U << 7U,
  kReasonBudgetExceeded = 1U << 8U,  // the change set did not fit: blocks pending
  kReasonBusOffRecovered = 1U << 9U,
  kReasonLinkDownRecovered = 1U << 10U,
  kReasonTxDropped = 1U << 11U,  // frames were refused (ENOBUFS) and paced to later jobs
  kReasonSnapshotStale = 1U << 12U,
  kReasonRefreshRunning = 1U << 13U,
  kReasonNoSnapshot = 1U << 14U,
};

namespace header {
inline constexpr Field kPage{12, 4, false};  // the DBC's multiplexer
inline constexpr Field kSeq{16, 8, false};
// page 0
inline constexpr Field kTimestampMs{24, 32, false};  // vehicle time base, ms mod 2^32
inline constexpr Field kCostLevels{56, 4, false};
inline constexpr Field kRefreshFlag{60, 1, false};  // a full refresh started with this snapshot
// page 1, 2
inline constexpr Field kOriginX{24, 32, true};  // region corner, map frame, 0.01 m
inline constexpr Field kCellsX{56, 8, false};
inline constexpr Field kOriginY{24, 32, true};
inline constexpr Field kCellsY{56, 8, false};
// page 3
inline constexpr Field kHeading{24, 16, false};     // 2*pi/65536 rad, from map +x, CCW
inline constexpr Field kResolution{40, 16, false};  // 0.001 m
inline constexpr Field kLethalP{56, 8, false};      // 1/250
// page 4, 5
inline constexpr Field kVehicleX{24, 32, true};  // 0.01 m
inline constexpr Field kVehicleY{24, 32, true};
inline constexpr std::uint8_t kPageCount = 6;
}  // namespace header

namespace cells {
inline constexpr Field kBlockIndex{12, 12, false};
inline constexpr Field kSeq{24, 8, false};
inline constexpr unsigned kFirstCellBit = 32;
inline constexpr unsigned kCellBits = 4;
inline constexpr unsigned kPerClassicFrame = 8;
inline constexpr unsigned kPerFdFrame = (kFdCellsLen * 8U - fd_bit(kFirstCellBit)) / kCellBits;
static_assert(kPerFdFrame == 116);
}  // namespace cells

namespace commit {
inline constexpr Field kFlags{12, 4, false};
inline constexpr Field kSeq{16, 8, false};
inline constexpr Field kCellFrames{24, 16, false};
inline constexpr Field kRegionCrc{40, 16, false};
inline constexpr Field kPendingBlocks{56, 8, false};  // saturates at 255
inline constexpr std::uint8_t kFlagTruncated = 1U;    // pending blocks remain
inline constexpr std::uint8_t kFlagRefreshDone = 2U;  // every block sent since the refresh began
}  // namespace commit

// Cell codes (4 bits): 0..levels-1 cost bins over [0, lethal_p), then lethal, then unknown.
// Unknown is all ones so that a cost of 0 can never be read from a cell we know nothing of.
inline constexpr std::uint8_t kCodeLethal = 14;
inline constexpr std::uint8_t kCodeUnknown = 15;
inline constexpr std::uint8_t kMaxCostLevels = 14;

// Region capacity: the DBC's CellsX and CellsY are at most 255 and its BlockIndex spans
// 12 bits, but the receiver's buffers are sized for the region the DBC documents as the
// deployed maximum (BA_ TsMaxRegionCells): 64 x 64 cells.
inline constexpr std::uint32_t kMaxRegionCells = 4096;
inline constexpr std::uint32_t kMaxCellsPerAxis = 255;

// Scales of the header's physical values.
inline constexpr double kPositionScaleM = 0.01;
inline constexpr double kResolutionScaleM = 0.001;
inline constexpr double kLethalScale = 1.0 / 250.0;
inline constexpr double kHeadingScaleRad = 6.283185307179586 / 65536.0;

}  // namespace terrastat::cancost
