// Ethernet MAC stub: a transmit queue of `ethernet.queue_packets` UDP packets (the one on the wire
// included: it leaves the queue when its last byte has been sent) and a line of ethernet.rate_mbps.
// Each frame occupies the wire for preamble (8) + frame (at least 60) + FCS (4) bytes, then the
// inter-frame gap (12). Every frame goes to on_sent (ethernet.pcap), stamped with its start time.
#pragma once

#include <tlm_utils/simple_target_socket.h>

#include <deque>
#include <functional>
#include <systemc>
#include <tlm>

#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "ethernet_config.hpp"
#include "io/results.hpp"

namespace binofeat::model {

class EthernetMac : public sc_core::sc_module {
  public:
    tlm_utils::simple_target_socket<EthernetMac> arm2eth;

    EthernetMac(sc_core::sc_module_name name, const EthernetConfig& cfg, Stats& stats,
                Tracer& tracer);
    // Called with each frame as it starts on the wire.
    std::function<void(PcapRecord&&)> on_sent;

  private:
    void accept(tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    void run();

    EthernetConfig cfg_;
    Stats& stats_;
    double byte_ps_;  // one byte on the line
    sc_core::sc_time wire_time(std::size_t bytes) const {
        return sc_core::sc_time(static_cast<double>(bytes) * byte_ps_, sc_core::SC_PS);
    }
    std::deque<std::vector<std::uint8_t>> queue_;
    sc_core::sc_event pushed_, popped_;
    std::uint16_t ip_id_ = 0;
    Activity& activity_;
    Probe queue_probe_, frame_;
    Stats::Level queue_fill_;
};

}  // namespace binofeat::model
