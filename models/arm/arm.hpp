// The ARM APU as a stub with real traffic: at boot it enables capture over AXI-Lite; on each
// DMA interrupt it reads the descriptor registers, reads the frame's results from DDR, packs
// them into UDP payloads (docs/formats.md) and hands each packet to the Ethernet MAC, then
// acknowledges the descriptor. Software costs are cycles of the processor clock.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <systemc>
#include <tlm>

#include "algorithm/match.hpp"
#include "arm_config.hpp"
#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"

namespace binofeat::model {

// What the software knows of the rest of the SoC (the driver's constants).
struct ArmSoftware {
    MatchParams thresholds;                      // programmed into the match executor at boot
    bool binocular = true;                       // whether the right capture is enabled
    std::uint64_t result_ring_bytes;             // the DMA's result ring (dma.ring_bytes)
    int udp_payload_bytes = 1472;                // per packet (ethernet.max_payload)
    int coordinate_bits = kPaperCoordinateBits;  // of the result words (soc.coordinate_bits)
};

class Arm : public sc_core::sc_module {
  public:
    tlm_utils::simple_initiator_socket<Arm> arm2ddr;
    tlm_utils::simple_initiator_socket<Arm> arm2dma;                       // AXI-Lite
    tlm_utils::simple_initiator_socket<Arm> arm2cap_l, arm2cap_r, arm2me;  // AXI-Lite
    tlm_utils::simple_initiator_socket<Arm> arm2eth;
    sc_core::sc_in<bool> irq;

    // `port`: the processor's AXI port to DDR.
    Arm(sc_core::sc_module_name name, const ArmConfig& cfg, const ArmSoftware& software,
        const AxiPort& port, const Clock& pl, Stats& stats, Tracer& tracer);

  private:
    void run();
    std::uint32_t reg(tlm_utils::simple_initiator_socket<Arm>& s, std::uint32_t offset, bool write,
                      std::uint32_t value = 0);

    ArmConfig cfg_;
    ArmSoftware software_;
    AxiPort port_;
    const Clock& pl_;
    Clock cpu_;
    Stats& stats_;
    AxiInFlight in_flight_;  // the master's bursts waiting for their response
    Activity& activity_;
    Probe frame_;
};

}  // namespace binofeat::model
