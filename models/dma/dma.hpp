// DMA: drains the Tx FIFO one word per clock, writes the results to the DDR result ring in
// AXI4 bursts, and at each frame's end-of-frame word posts a descriptor (frame, count, address)
// and raises the interrupt. Registers (AXI-Lite): STATUS, FRAME, COUNT, ADDR, ACK. The ring is
// never overwritten before the ARM has acknowledged what is in it: a burst that would reach
// unacknowledged results waits (the back-pressure reaches the match executor through the Tx
// FIFO). A frame with more results than the whole ring keeps the first ring's worth and counts
// the rest as dropped.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <deque>
#include <systemc>
#include <tlm>

#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/registers.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "dma_config.hpp"
#include "tx_fifo/tx_fifo.hpp"

namespace binofeat::model {

class Dma : public sc_core::sc_module {
  public:
    tlm_utils::simple_initiator_socket<Dma> dma2ddr;
    tlm_utils::simple_target_socket<RegisterFile> regs;
    sc_core::sc_out<bool> irq;

    // `register_access_cycles`: the processor's AXI-Lite access time (arm.reg_access_cycles);
    // `port`: the HP port it writes the ring through (its bursts are the port's longest).
    Dma(sc_core::sc_module_name name, const DmaConfig& cfg, int register_access_cycles,
        const AxiPort& port, const Clock& pl, TxFifo& tx, Stats& stats, Tracer& tracer);

  private:
    struct Descriptor {
        std::uint32_t frame, count, address;
        std::uint64_t start;  // ring offset (bytes written before the frame)
    };
    void run();
    void writer();
    void post(std::vector<std::uint8_t>& bytes);
    void burst(std::vector<std::uint8_t>& bytes);
    void publish();

    DmaConfig cfg_;
    AxiPort port_;
    const Clock& pl_;
    TxFifo& tx_;
    Stats& stats_;
    RegisterFile regfile_;
    static constexpr std::size_t kDescriptors = 4;  // descriptor queue depth
    std::deque<Descriptor> done_;
    sc_core::sc_event retired_;
    // Assembled bursts waiting for the write engine: the intake goes on popping the Tx FIFO
    // while a burst's data crosses the port.
    static constexpr std::size_t kBurstBuffers = 2;
    std::deque<std::vector<std::uint8_t>> outbox_;
    bool writing_ = false;
    sc_core::sc_event posted_, written_;
    std::uint64_t ring_;              // bytes
    std::uint64_t offset_ = 0;        // bytes written to the ring so far (mod ring_: where)
    std::uint64_t frame_start_ = 0;   // offset_ at the current frame's first word
    sc_core::sc_time last_response_;  // of the bursts posted so far
    AxiInFlight in_flight_;           // the master's bursts waiting for their response
    Activity& activity_;
    Probe irq_probe_, pending_;
};

}  // namespace binofeat::model
