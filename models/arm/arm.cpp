#include "arm/arm.hpp"

#include "common/address_map.hpp"
#include "common/axi.hpp"
#include "io/results.hpp"

namespace binofeat::model {

Arm::Arm(sc_core::sc_module_name name, const ArmConfig& cfg, const ArmSoftware& software,
         const AxiPort& port, const Clock& pl, Stats& stats, Tracer& tracer)
    : sc_module(name),
      arm2ddr("arm2ddr"),
      arm2dma("arm2dma"),
      arm2cap_l("arm2cap_l"),
      arm2cap_r("arm2cap_r"),
      arm2me("arm2me"),
      arm2eth("arm2eth"),
      irq("irq"),
      cfg_(cfg),
      software_(software),
      port_(port),
      pl_(pl),
      cpu_(cfg.clock_mhz),
      stats_(stats),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))) {
    frame_ = tracer.probe(basename(), "frame", 16);
    SC_HAS_PROCESS(Arm);
    SC_THREAD(run);
}

std::uint32_t Arm::reg(tlm_utils::simple_initiator_socket<Arm>& s, std::uint32_t offset, bool write,
                       std::uint32_t value) {
    sc_core::wait(transact(s, write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND, offset,
                           reinterpret_cast<std::uint8_t*>(&value), 4));
    return value;
}

void Arm::run() {
    // Boot: program the match executor's checks, then start capture.
    const MatchParams& mp = software_.thresholds;
    reg(arm2me, 0x0, true, static_cast<std::uint32_t>(mp.hamming_threshold));
    reg(arm2me, 0x4, true, static_cast<std::uint32_t>(mp.parallel_tolerance));
    reg(arm2me, 0x8, true, static_cast<std::uint32_t>(mp.max_disparity));
    reg(arm2me, 0x10, true, static_cast<std::uint32_t>(mp.ratio_percent));
    reg(arm2me, 0x14, true, mp.left_right ? 1u : 0u);
    reg(arm2cap_l, 0x0, true, 1);
    if (software_.binocular) reg(arm2cap_r, 0x0, true, 1);
    const std::size_t per_packet =
        static_cast<std::size_t>(software_.udp_payload_bytes - static_cast<int>(kPayloadHeader)) /
        8;
    const AxiMaster master = port_.master(axi_id::arm, &in_flight_);
    std::vector<std::uint8_t> bytes;
    std::vector<std::uint64_t> words;
    while (true) {
        if (!irq.read()) sc_core::wait(irq.posedge_event());
        cpu_.wait_until(cpu_.now_edge() + static_cast<std::uint64_t>(cfg_.irq_latency_cycles));
        const sc_core::sc_time start = sc_core::sc_time_stamp();
        sc_core::sc_time working_since = start;  // busy, apart from waiting for the MAC
        const std::uint32_t frame = reg(arm2dma, 0x04, false);
        const std::uint32_t count = reg(arm2dma, 0x08, false);
        const std::uint32_t addr = reg(arm2dma, 0x0C, false);
        frame_.set(frame);
        bytes.assign(count * 8u, 0);
        // The frame's words, as outstanding burst reads; a frame may wrap the result ring.
        const std::uint64_t first = addr - AddressMap::kResultBase;
        const std::size_t head = std::min<std::size_t>(
            bytes.size(), static_cast<std::size_t>(software_.result_ring_bytes) - first);
        const sc_core::sc_time head_done =
            sc_core::sc_time_stamp() +
            burst_run(arm2ddr, master, tlm::TLM_READ_COMMAND, addr, bytes.data(), head).response;
        const sc_core::sc_time tail_done =
            sc_core::sc_time_stamp() + burst_run(arm2ddr, master, tlm::TLM_READ_COMMAND,
                                                 AddressMap::kResultBase, bytes.data() + head,
                                                 bytes.size() - head)
                                           .response;
        const sc_core::sc_time done = std::max(head_done, tail_done);
        if (done > sc_core::sc_time_stamp()) sc_core::wait(done - sc_core::sc_time_stamp());
        words.assign(count, 0);
        for (std::size_t i = 0; i < count; ++i) {
            for (int b = 0; b < 8; ++b)
                words[i] = (words[i] << 8) | bytes[i * 8 + static_cast<std::size_t>(b)];
        }
        // At least one packet per frame, so the PC sees every frame end.
        std::size_t sent = 0;
        int seq = 0;
        do {
            const std::size_t n = std::min(per_packet, words.size() - sent);
            const std::uint64_t software = cpu_.now_edge() +
                                           static_cast<std::uint64_t>(cfg_.per_packet_cycles) +
                                           static_cast<std::uint64_t>(cfg_.per_result_cycles) * n;
            // Busy while the software builds the packet (recorded now: a long packet is work
            // in progress, not an idle SoC, for the watchdog).
            activity_.add(working_since, cpu_.at(software));
            cpu_.wait_until(software);
            std::vector<std::uint8_t> payload =
                make_payload(static_cast<int>(frame), seq++, sent + n == words.size(),
                             words.data() + sent, n, software_.coordinate_bits);
            // The MAC's queue may be full: the call returns when the packet is taken.
            const sc_core::sc_time before = sc_core::sc_time_stamp();
            sc_core::wait(transact(arm2eth, tlm::TLM_WRITE_COMMAND, frame, payload.data(),
                                   static_cast<unsigned>(payload.size())));
            if (sc_core::sc_time_stamp() > before) {
                activity_.add(working_since, before);
                stats_.stall(basename(), "ethernet_queue", sc_core::sc_time_stamp() - before);
                working_since = sc_core::sc_time_stamp();
            }
            sent += n;
        } while (sent < words.size());
        reg(arm2dma, 0x10, true, 1);
        activity_.add(working_since, sc_core::sc_time_stamp());
        stats_.stage(basename(), static_cast<int>(frame), start, sc_core::sc_time_stamp());
    }
}

}  // namespace binofeat::model
