#include "dma/dma.hpp"

#include "common/address_map.hpp"
#include "common/axi.hpp"

namespace binofeat::model {

Dma::Dma(sc_core::sc_module_name name, const DmaConfig& cfg, int register_access_cycles,
         const AxiPort& port, const Clock& pl, TxFifo& tx, Stats& stats, Tracer& tracer)
    : sc_module(name),
      dma2ddr("dma2ddr"),
      regs("regs"),
      irq("irq"),
      cfg_(cfg),
      port_(port),
      pl_(pl),
      tx_(tx),
      stats_(stats),
      regfile_(
          {{0x00, "STATUS", Access::RO, 0, "bit 0: a finished frame is waiting (the interrupt)"},
           {0x04, "FRAME", Access::RO, 0, "frame of the oldest waiting descriptor"},
           {0x08, "COUNT", Access::RO, 0, "its result words"},
           {0x0C, "ADDR", Access::RO, 0, "its first word's DDR address"},
           {0x10, "ACK", Access::WO, 0, "write 1: retire the descriptor"}}),
      ring_(static_cast<std::uint64_t>(cfg.ring_bytes)),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))) {
    regs.register_b_transport(&regfile_, &RegisterFile::b_transport);
    regfile_.set_access_time(pl_.at(static_cast<std::uint64_t>(register_access_cycles)));
    regfile_.on_write([this](const std::string& reg, std::uint32_t v) {
        if (reg == "ACK" && (v & 1) && !done_.empty()) {
            done_.pop_front();
            publish();
            retired_.notify(sc_core::SC_ZERO_TIME);
        }
    });
    irq_probe_ = tracer.probe(basename(), "irq", 1);
    pending_ = tracer.probe(basename(), "descriptors", 4);
    SC_HAS_PROCESS(Dma);
    SC_THREAD(run);
    SC_THREAD(writer);
}

void Dma::publish() {
    const bool any = !done_.empty();
    regfile_.set("STATUS", any ? 1 : 0);
    if (any) {
        regfile_.set("FRAME", done_.front().frame);
        regfile_.set("COUNT", done_.front().count);
        regfile_.set("ADDR", done_.front().address);
    }
    irq.write(any);
    irq_probe_.set(any);
    pending_.set(done_.size());
}

// Posts a burst and goes on draining the FIFO; only the frame's end waits for the last write
// response. A burst waits while it would overwrite results the ARM has not acknowledged; one
// that would run past the end of the ring is split there.
void Dma::burst(std::vector<std::uint8_t>& bytes) {
    if (bytes.empty()) return;
    const sc_core::sc_time wait_from = sc_core::sc_time_stamp();
    while (offset_ + bytes.size() > (done_.empty() ? frame_start_ : done_.front().start) + ring_)
        sc_core::wait(retired_);
    if (sc_core::sc_time_stamp() > wait_from)
        stats_.stall(basename(), "result_ring", sc_core::sc_time_stamp() - wait_from);
    const std::uint64_t at = offset_ % ring_;
    const std::size_t head = std::min<std::size_t>(bytes.size(), ring_ - at);
    // At most a burst: one transaction, or two at a 4 KB boundary or the ring's end.
    const AxiMaster master = port_.master(axi_id::dma, &in_flight_);
    sc_core::sc_time d = burst_run(dma2ddr, master, tlm::TLM_WRITE_COMMAND,
                                   AddressMap::kResultBase + at, bytes.data(), head)
                             .response;
    if (head < bytes.size()) {
        d = std::max(d, burst_run(dma2ddr, master, tlm::TLM_WRITE_COMMAND, AddressMap::kResultBase,
                                  bytes.data() + head, bytes.size() - head)
                            .response);
    }
    last_response_ = std::max(last_response_, sc_core::sc_time_stamp() + d);
    offset_ += bytes.size();
    bytes.clear();
}

// Hands a full (or a frame's last) burst to the write engine; waits while its buffers are full.
void Dma::post(std::vector<std::uint8_t>& bytes) {
    if (bytes.empty()) return;
    const sc_core::sc_time wait_from = sc_core::sc_time_stamp();
    while (outbox_.size() >= kBurstBuffers) sc_core::wait(written_);
    if (sc_core::sc_time_stamp() > wait_from)
        stats_.stall(basename(), "burst_buffers", sc_core::sc_time_stamp() - wait_from);
    outbox_.push_back(std::move(bytes));
    bytes.clear();
    posted_.notify(sc_core::SC_ZERO_TIME);
}

void Dma::writer() {
    while (true) {
        while (outbox_.empty()) sc_core::wait(posted_);
        writing_ = true;
        burst(outbox_.front());
        outbox_.pop_front();
        writing_ = false;
        written_.notify(sc_core::SC_ZERO_TIME);
    }
}

void Dma::run() {
    const std::size_t burst_bytes = static_cast<std::size_t>(port_.beat_bytes * port_.max_beats);
    const std::size_t beat = static_cast<std::size_t>(port_.beat_bytes);
    const std::string name = basename();
    std::vector<std::uint8_t> bytes;
    std::uint32_t count = 0;
    std::uint64_t dropped = 0;
    sc_core::sc_time frame_start;
    bool started = false;
    while (true) {
        const TxWord w = tx_.pop();
        const std::uint64_t cycle = pl_.now_edge();
        pl_.wait_until(cycle);
        if (!started) {
            frame_start = sc_core::sc_time_stamp();
            frame_start_ = offset_;
            started = true;
        }
        if (!w.eof) {
            const std::uint64_t word_cycles = (8 + beat - 1) / beat;
            activity_.add(pl_.at(cycle), pl_.at(cycle + word_cycles));
            if ((static_cast<std::uint64_t>(count) + 1) * 8 > ring_) {
                ++dropped;  // the frame alone fills the ring
                pl_.wait_until(cycle + word_cycles);
                continue;
            }
            // A 64-bit word per beat (narrower buses take several beats).
            for (int b = 7; b >= 0; --b)
                bytes.push_back(static_cast<std::uint8_t>(w.word >> (8 * b)));
            ++count;
            pl_.wait_until(cycle + word_cycles);
            if (bytes.size() >= burst_bytes) post(bytes);
            continue;
        }
        post(bytes);
        while (!outbox_.empty() || writing_) sc_core::wait(written_);
        if (last_response_ > sc_core::sc_time_stamp()) {
            activity_.add(sc_core::sc_time_stamp(), last_response_);
            sc_core::wait(last_response_ - sc_core::sc_time_stamp());
        }
        const auto address =
            static_cast<std::uint32_t>(AddressMap::kResultBase + frame_start_ % ring_);
        // The next frame starts on a burst boundary of the ring.
        offset_ = (offset_ + burst_bytes - 1) / burst_bytes * burst_bytes;
        const sc_core::sc_time wait_from = sc_core::sc_time_stamp();
        while (done_.size() >= kDescriptors) sc_core::wait(retired_);  // queue full: stall
        if (sc_core::sc_time_stamp() > wait_from)
            stats_.stall(name, "descriptor_queue", sc_core::sc_time_stamp() - wait_from);
        done_.push_back({static_cast<std::uint32_t>(w.frame), count, address, frame_start_});
        publish();
        stats_.stage(name, w.frame, frame_start, sc_core::sc_time_stamp());
        stats_.frame_value(w.frame, "results", count);
        if (dropped > 0) {
            stats_.frame_value(w.frame, "results_dropped", dropped);
            stats_.count("dma.results_dropped", dropped);
        }
        count = 0;
        dropped = 0;
        frame_start_ = offset_;
        started = false;
    }
}

}  // namespace binofeat::model
