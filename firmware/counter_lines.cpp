#include "firmware/counter_lines.hpp"

#include "firmware/summary_format.hpp"

namespace terrastat::firmware {

std::string can_ins_counts(const LiveCanInsSource& c) {
  const LiveCanInsCounters& k = c.counters();
  const hal::ins::InsCanStats& d = c.decoder();
  const hal::n2k::FastPacketStats& f = c.fast_packets();
  const hal::ins::ClockMappingStats& clk = c.clock();
  return format(
      "  can:    %llu frames, %llu INS samples, %llu error frames, %llu link down, "
      "%llu receive errors, %llu without kernel stamp, %llu jobs at the frame limit; "
      "decoder: %llu messages, %llu ignored PGN, %llu bad payload, %llu waiting for "
      "the week, %llu unpaired; fast packets: %llu completed, %llu sequence errors, "
      "%llu orphans, %llu stale, %llu no slot; INS clock: %llu observations, %llu "
      "rejected\n",
      u64(k.frames), u64(k.samples), u64(k.error_frames), u64(k.link_down), u64(k.receive_errors),
      u64(k.no_stamp), u64(k.frame_limit), u64(d.messages), u64(d.ignored_pgn), u64(d.bad_payload),
      u64(d.waiting_for_week), u64(d.unpaired), u64(f.completed), u64(f.sequence_errors),
      u64(f.orphan), u64(f.stale), u64(f.no_slot), u64(clk.observations),
      u64(clk.rejected_latency));
}

std::string udp_counts(const LiveLidarSource& l) {
  const hal::velodyne::ReceiverCounters& rx = l.receiver().counters();
  return format(
      "  udp:    %llu datagrams, %llu wrong source, %llu wrong size, %llu without "
      "kernel stamp, %llu receive errors, %llu jobs at the batch limit; receive buffer %d of "
      "%d KiB\n",
      u64(rx.datagrams), u64(rx.wrong_source), u64(rx.wrong_size), u64(rx.missing_timestamp),
      u64(rx.receive_errors), u64(l.counters().batch_limit), l.receive_buffer_granted() / 1024,
      l.receive_buffer_asked() / 1024);
}

std::string serial_counts(const LiveInsSource& ins) {
  const hal::serial::SerialStats& ser = ins.port().stats();
  const hal::ins::ClockMappingStats& clk = ins.clock();
  return format(
      "  serial: %llu bytes in %llu reads, %llu full reads, %llu read errors, %llu "
      "hang-ups; INS clock: %llu observations, %llu rejected, %llu PPS edges, %llu "
      "PPS rejected\n",
      u64(ser.bytes_read), u64(ser.reads), u64(ser.full_reads), u64(ins.counters().read_errors),
      u64(ins.counters().hangups), u64(clk.observations), u64(clk.rejected_latency),
      u64(clk.pps_edges), u64(clk.pps_rejected));
}

std::string can_tx_counts(const CanCostPublisher& can) {
  const hal::CostTxCounters& c = can.transmitter();
  const cancost::LinkReport& l = can.transmitter_state().link();
  return format(
      "  can tx: %llu frames, %llu cycles planned, %llu completed, %llu deferred, %llu "
      "abandoned; refused: %llu no buffer (ENOBUFS), %llu would block, %llu bus-off, "
      "%llu link down, %llu errors; %u bus-off and %u link-down events; %llu jobs "
      "inhibited\n",
      u64(c.frames_sent), u64(c.cycles_planned), u64(c.cycles_completed), u64(c.cycles_deferred),
      u64(c.cycles_abandoned), u64(c.tx_no_buffer), u64(c.tx_would_block), u64(c.tx_bus_off),
      u64(c.tx_link_down), u64(c.tx_errors), l.bus_off_events, l.link_down_events,
      u64(can.inhibited_jobs()));
}

}  // namespace terrastat::firmware
