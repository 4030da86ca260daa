// The SoC of Figure 1, built from a SocConfig: two cameras and captures (one in monocular
// mode), the AXI interconnect + DDR with the ping-pong frame buffers, rectification, the
// feature extractor, the multi buffer, the match executor with its Tx FIFO, DMA, the ARM stub
// and the Ethernet MAC. sc_main and the tests build one per SystemC kernel.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <systemc>
#include <vector>

#include "arm.hpp"
#include "camera.hpp"
#include "capture.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "config.hpp"
#include "ddr.hpp"
#include "dma.hpp"
#include "ethernet.hpp"
#include "feature_extractor.hpp"
#include "frame_source.hpp"
#include "match_executor.hpp"
#include "multi_buffer.hpp"
#include "rectifier.hpp"

namespace binofeat::model {

class Soc : public sc_core::sc_module {
  public:
    // `frames`: processed frames after which the simulation stops.
    Soc(sc_core::sc_module_name name, const SocConfig& cfg, FrameSource& source, int frames,
        Tracer& tracer);

    Stats stats;
    std::vector<ImageFeatures> features;  // what the extractor wrote into the multi buffer
    const std::vector<PcapRecord>& packets() const { return eth->sent(); }
    // The matches the PC received, decoded from the Ethernet frames, in reference order.
    std::vector<Match> received_matches() const;
    std::uint64_t ddr_bytes_read() const { return ddr->bytes_read(); }
    std::uint64_t ddr_bytes_written() const { return ddr->bytes_written(); }
    std::uint64_t ddr_busy_cycles() const { return ddr->busy_cycles(); }

  private:
    SocConfig cfg_;
    Clock pl_;
    AddressMap address_map_;
    RectifyMap maps_[2];
    sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS>
        irq_;  // DMA sets it, a register write clears it
    int captures_enabled_ = 0;
    // Stands in for the right capture's registers in monocular mode: every access fails.
    std::unique_ptr<tlm_utils::simple_target_socket<Soc>> no_regs_;
    void no_regs(tlm::tlm_generic_payload& p, sc_core::sc_time&) {
        p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    }

  public:
    std::unique_ptr<Ddr> ddr;
    std::unique_ptr<FrameBuffers> frame_buffers;
    std::unique_ptr<Camera> camera[2];
    std::unique_ptr<Capture> capture[2];
    std::unique_ptr<Rectifier> rect;
    std::unique_ptr<MultiBuffer> mb;
    std::unique_ptr<FeatureExtractor> fe;
    std::unique_ptr<TxFifo> tx_fifo;
    std::unique_ptr<MatchExecutor> me;
    std::unique_ptr<Dma> dma;
    std::unique_ptr<Arm> arm;
    std::unique_ptr<EthernetMac> eth;
};

}  // namespace binofeat::model
