// The SoC of Figure 1, built from a SocConfig: two cameras and captures (one in monocular
// mode), the AXI interconnect + DDR with the frame buffers, rectification, the feature
// extractor, the multi buffer, the match executor with its Tx FIFO, DMA, the ARM stub and the
// Ethernet MAC. sc_main and the tests build one per SystemC kernel. The SoC also decides when
// the run ends (docs/timing.md, "When a run stops") and why.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <systemc>
#include <vector>

#include "arm/arm.hpp"
#include "camera/camera.hpp"
#include "capture/capture.hpp"
#include "common/performance.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "ddr/ddr.hpp"
#include "dma/dma.hpp"
#include "ethernet/ethernet.hpp"
#include "feature_extractor/feature_extractor_factory.hpp"
#include "frame_buffers/frame_buffers.hpp"
#include "io/frame_source.hpp"
#include "io/frame_work.hpp"
#include "match_executor/match_executor_factory.hpp"
#include "multi_buffer/multi_buffer.hpp"
#include "rectifier/rectifier_base.hpp"
#include "soc_config.hpp"
#include "tx_fifo/tx_fifo.hpp"

namespace binofeat::model {

// How long a run goes: `frames` processed frames, or with `until_steady` until the figures have
// converged (at most `frames`). A finite input ends the run earlier.
struct RunLength {
    int frames = 10;
    bool until_steady = false;
    // Asked at each frame boundary: true ends the run there (status "interrupted").
    std::function<bool()> interrupted;
};

// Where the SoC's results go as they appear, so that a run holds none of them: each image's
// features as the extractor wrote them into the multi buffer, and each Ethernet frame as it
// starts on the wire.
class ResultSink {
  public:
    virtual ~ResultSink() = default;
    virtual void image_features(ImageFeatures&& f) = 0;
    virtual void packet(PcapRecord&& r) = 0;
};

class Soc : public sc_core::sc_module {
  public:
    // `threads` > 1: that many worker threads read the frames ahead and run the extractor's
    // algorithm on them ahead of the simulation (frame_work.hpp); the outputs do not change.
    Soc(sc_core::sc_module_name name, const SocConfig& cfg, FrameSource& source, RunLength length,
        Tracer& tracer, ResultSink& results, int threads = 1);

    Stats stats;
    nlohmann::ordered_json ddr_figures(const sc_core::sc_time& end) const {
        return ddr->figures(end);
    }
    // The blocks in pipeline order, as named in stats.json and the VCD.
    std::vector<std::string> blocks() const;
    Performance performance() const;
    // The CPU seconds the worker threads' tasks have used (0 without workers).
    double worker_cpu_seconds() const { return work_ ? work_->cpu_seconds() : 0.0; }
    // The share of extractor rows whose key points the worker threads had found (0 without).
    double rows_expected_share() const {
        return feature_extractor && feature_extractor->rows()
                   ? static_cast<double>(feature_extractor->rows_expected()) /
                         static_cast<double>(feature_extractor->rows())
                   : 0.0;
    }

    // Writes the trace up to what can no longer change (called at every frame boundary and by
    // the caller at the end); with --vcd-frames it also finds the window as the frames run.
    void advance_trace(bool end = false);

    // Why the run stopped (docs/timing.md, "When a run stops"): status "ok" (reason: target
    // reached, input exhausted, converged), "degraded" (it ended so but lost data),
    // "unconverged" (--frames auto reached its cap first), "unsustainable" / "stalled" (the
    // watchdog) or "interrupted". The reason names each loss with its count. Empty while
    // running.
    std::string status, reason;
    bool stopped() const { return !status.empty(); }
    // Whether the run ended as asked (ok, degraded or unconverged), not by the watchdog or a
    // signal.
    bool completed() const {
        return status == "ok" || status == "degraded" || status == "unconverged";
    }

    // One kind of data the run lost: its key in stats.json's "drops", its count, and the
    // words the reason and the summary use ("14745 key-point records (full multi-buffer
    // section)").
    struct Loss {
        std::string kind;
        std::uint64_t count = 0;
        std::string what;
    };
    // Every kind of loss that occurred so far, in pipeline order (docs/timing.md, "What is a
    // loss").
    std::vector<Loss> losses() const;

  private:
    // The constructor's parts, in the order the blocks are built (and their processes made).
    void build_memory();
    void build_sensors(FrameSource& frames);
    void build_chain(ResultSink& results);
    void connect();
    void set_watchdog();
    void control();
    // Ends the run with `st` and `why`; a run that would be "ok" but lost data is "degraded",
    // and every status's reason names the losses.
    void stop(const std::string& st, const std::string& why);

    SocConfig cfg_;
    RunLength length_;
    Clock pl_;
    AddressMap address_map_;
    RectifyMap maps_[2];
    std::unique_ptr<FrameWork> work_;  // the worker threads, if any
    sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS>
        irq_;  // DMA sets it, a register write clears it
    int captures_enabled_ = 0;
    int input_frames_ = -1;  // camera frames the input holds, once its end has been reached
    sc_core::sc_event input_end_;
    std::uint64_t watchdog_ps_ = 0;
    Tracer& tracer_;
    // The check mode's one choice: the PL clock of the cycle-level twins, which each block's
    // factory then builds (null: the transaction-level blocks).
    std::unique_ptr<ClockTick> twin_clock_;
    // How far behind the simulation time a block may still record a change (docs/tracing.md).
    std::uint64_t trace_lag_ps_ = 0;
    std::size_t lag_scanned_ = 0;  // frames whose latency trace_lag_ps_ has seen
    int floor_scanned_ = -1;       // the latest frame before --vcd-frames' first seen registered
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
    // The processing chain: in check mode, each block is its cycle-level twin.
    std::unique_ptr<RectifierBase> rectifier;
    std::unique_ptr<MultiBuffer> multi_buffer;
    std::unique_ptr<FeatureExtractorInterface> feature_extractor;
    std::unique_ptr<TxFifo> tx_fifo;
    std::unique_ptr<MatchExecutorInterface> match_executor;
    std::unique_ptr<Dma> dma;
    std::unique_ptr<Arm> arm;
    std::unique_ptr<EthernetMac> ethernet;
};

}  // namespace binofeat::model
