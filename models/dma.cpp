#include "dma.hpp"

#include "common/axi.hpp"
#include "ddr.hpp"

namespace binofeat::model {

Dma::Dma(sc_core::sc_module_name name, const SocConfig& cfg, const Clock& pl, TxFifo& tx,
         Stats& stats, Tracer& tracer)
    : sc_module(name),
      dma2ddr("dma2ddr"),
      regs("regs"),
      irq("irq"),
      cfg_(cfg),
      pl_(pl),
      tx_(tx),
      stats_(stats),
      regfile_(
          {{0x00, "STATUS", Access::RO, 0, "bit 0: a finished frame is waiting (the interrupt)"},
           {0x04, "FRAME", Access::RO, 0, "frame of the oldest waiting descriptor"},
           {0x08, "COUNT", Access::RO, 0, "its result words"},
           {0x0C, "ADDR", Access::RO, 0, "its first word's DDR address"},
           {0x10, "ACK", Access::WO, 0, "write 1: retire the descriptor"}}) {
    regs.register_b_transport(&regfile_, &RegisterFile::b_transport);
    regfile_.set_access_time(pl_.at(static_cast<std::uint64_t>(cfg_.arm.reg_access_cycles)));
    regfile_.on_write([this](const std::string& reg, std::uint32_t v) {
        if (reg == "ACK" && (v & 1) && !done_.empty()) {
            done_.pop_front();
            publish();
            retired_.notify(sc_core::SC_ZERO_TIME);
        }
    });
    busy_ = tracer.probe(basename(), "busy", 1);
    irq_probe_ = tracer.probe(basename(), "irq", 1);
    pending_ = tracer.probe(basename(), "descriptors", 4);
    SC_HAS_PROCESS(Dma);
    SC_THREAD(run);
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
// response. A burst that would run past the end of the result ring is split there.
void Dma::burst(std::vector<std::uint8_t>& bytes) {
    if (bytes.empty()) return;
    const std::uint64_t at = offset_ % AddressMap::kResultBytes;
    const std::size_t head = std::min<std::size_t>(bytes.size(), AddressMap::kResultBytes - at);
    sc_core::sc_time d = transact(dma2ddr, tlm::TLM_WRITE_COMMAND, AddressMap::kResultBase + at,
                                  bytes.data(), static_cast<unsigned>(head));
    if (head < bytes.size()) {
        d = std::max(d, transact(dma2ddr, tlm::TLM_WRITE_COMMAND, AddressMap::kResultBase,
                                 bytes.data() + head, static_cast<unsigned>(bytes.size() - head)));
    }
    last_response_ = std::max(last_response_, sc_core::sc_time_stamp() + d);
    offset_ += bytes.size();
    bytes.clear();
}

void Dma::run() {
    const std::size_t burst_bytes =
        static_cast<std::size_t>(cfg_.ddr.beat_bytes * cfg_.ddr.burst_beats);
    const std::size_t beat = static_cast<std::size_t>(cfg_.ddr.beat_bytes);
    std::vector<std::uint8_t> bytes;
    std::uint32_t count = 0;
    std::uint64_t frame_offset = 0;
    sc_core::sc_time frame_start;
    bool started = false;
    while (true) {
        const TxWord w = tx_.pop();
        const std::uint64_t cycle = pl_.now_edge();
        pl_.wait_until(cycle);
        if (!started) {
            frame_start = sc_core::sc_time_stamp();
            started = true;
        }
        busy_.set(1);
        if (!w.eof) {
            // A 64-bit word per beat (narrower buses take several beats).
            for (int b = 7; b >= 0; --b)
                bytes.push_back(static_cast<std::uint8_t>(w.word >> (8 * b)));
            ++count;
            pl_.wait_until(cycle + (8 + beat - 1) / beat);
            if (bytes.size() >= burst_bytes) burst(bytes);
            continue;
        }
        burst(bytes);
        if (last_response_ > sc_core::sc_time_stamp()) {
            sc_core::wait(last_response_ - sc_core::sc_time_stamp());
        }
        // Each frame starts on a burst boundary of the ring.
        const auto address = static_cast<std::uint32_t>(AddressMap::kResultBase +
                                                        frame_offset % AddressMap::kResultBytes);
        offset_ = (offset_ + burst_bytes - 1) / burst_bytes * burst_bytes;
        while (done_.size() >= kDescriptors) sc_core::wait(retired_);  // queue full: stall
        done_.push_back({static_cast<std::uint32_t>(w.frame), count, address});
        publish();
        busy_.set(0);
        stats_.stage("dma", w.frame, frame_start, sc_core::sc_time_stamp());
        stats_.busy(basename(), sc_core::sc_time_stamp() - frame_start);
        stats_.frame_value(w.frame, "results", count);
        count = 0;
        frame_offset = offset_;
        started = false;
    }
}

}  // namespace binofeat::model
