// The ARM APU as a stub with real traffic: at boot it enables capture over AXI-Lite; on each
// DMA interrupt it reads the descriptor registers, reads the frame's results from DDR, packs
// them into UDP payloads (docs/formats.md) and hands each packet to the Ethernet MAC, then
// acknowledges the descriptor. Software costs are cycles of the processor clock.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <systemc>
#include <tlm>

#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "config.hpp"

namespace binofeat::model {

class Arm : public sc_core::sc_module {
  public:
    tlm_utils::simple_initiator_socket<Arm> arm2ddr;
    tlm_utils::simple_initiator_socket<Arm> arm2dma;                       // AXI-Lite
    tlm_utils::simple_initiator_socket<Arm> arm2cap_l, arm2cap_r, arm2me;  // AXI-Lite
    tlm_utils::simple_initiator_socket<Arm> arm2eth;
    sc_core::sc_in<bool> irq;

    Arm(sc_core::sc_module_name name, const SocConfig& cfg, const Clock& pl, Stats& stats,
        Tracer& tracer);

  private:
    void run();
    std::uint32_t reg(tlm_utils::simple_initiator_socket<Arm>& s, std::uint32_t offset, bool write,
                      std::uint32_t value = 0);

    const SocConfig& cfg_;
    const Clock& pl_;
    Clock cpu_;
    Stats& stats_;
    AxiInFlight in_flight_;  // the master's bursts waiting for their response
    Activity& activity_;
    Probe frame_;
};

}  // namespace binofeat::model
