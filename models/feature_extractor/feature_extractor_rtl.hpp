// The feature extractor as RTL in the SoC (`feature_extractor.implementation=rtl`, docs/rtl.md):
// the verilated rtl/feature_extractor/ (one model per lane, feature_extractor_verilated.hpp),
// stepped one PL cycle per activation of an SC_METHOD woken by the twins' ClockTick, with a
// transactor on its sides: the rectifier's stream transfers become one beat per cycle from the
// cycle the transfer starts (as the TLM model takes them), a free multi-buffer section is
// acquired at an image's first beat (the stream stalls until there is one), and each record the
// RTL emits is written into the section in its cycle, the section closed in the cycle the RTL
// says the image is done. The RTL drives the SoC: its records are what the match executor reads.
//
// Beside it, the TLM FeatureExtractor runs as a shadow on the same transfers (through its own
// stream sockets; it gets the section the RTL's side acquired and writes into the wrapper, not the
// multi buffer). Each lane's records and section closes, with their cycles and values, go to the
// lane's CosimComparison (stats.json `cosim.feature_extractor`).
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <deque>
#include <memory>
#include <systemc>
#include <vector>

#include "algorithm/extractor.hpp"
#include "common/clock.hpp"
#include "common/clock_tick.hpp"
#include "common/cosim.hpp"
#include "common/stats.hpp"
#include "common/stream.hpp"
#include "common/tracer.hpp"
#include "feature_extractor/feature_extractor.hpp"
#include "feature_extractor/feature_extractor_interface.hpp"
#include "feature_extractor/feature_extractor_verilated.hpp"
#include "feature_extractor_config.hpp"
#include "multi_buffer/multi_buffer.hpp"

namespace binofeat::model {

class FeatureExtractorRtl : public sc_core::sc_module,
                            public FeatureExtractorInterface,
                            private FeatureExtractorShadowSides {
  public:
    tlm_utils::simple_initiator_socket<FeatureExtractorRtl> fe2mb;
    StreamTargetSocket<FeatureExtractorRtl>& rect2fe(int lane) {
        return *lanes_[static_cast<std::size_t>(lane)]->in;
    }

    // `models`: one verilated lane per extractor (cfg.count), verilated for width x height.
    FeatureExtractorRtl(sc_core::sc_module_name name, const FeatureExtractorConfig& cfg, int width,
                        int height, const ExtractorParams& algorithm,
                        std::vector<std::unique_ptr<VerilatedFeatureExtractor>> models,
                        const Clock& pl, const ClockTick& clock, MultiBuffer& mb, Stats& stats,
                        Tracer& tracer);
    tlm::tlm_initiator_socket<>& fe2mb_socket() override { return fe2mb; }
    std::uint64_t rows_expected() const override { return 0; }
    std::uint64_t rows() const override { return rows_; }
    nlohmann::ordered_json cosim_json() const override;
    // The RTL's own signals: `vcd_path` for one lane, with _L / _R before ".vcd" for two.
    bool trace_rtl(const std::string& vcd_path) override;

  private:
    struct Image {
        int section, frame, camera;
        std::uint64_t start = 0, last_beat = 0;
    };
    struct Beat {
        std::uint64_t cycle;
        std::uint8_t pixel;
        bool first;
    };
    struct Lane {
        std::unique_ptr<StreamTargetSocket<FeatureExtractorRtl>> in;
        std::unique_ptr<StreamInitiatorSocket> to_reference;
        std::unique_ptr<VerilatedFeatureExtractor> model;
        std::deque<Beat> beats;
        std::deque<Image> images;  // entered and not closed, oldest first
        sc_core::sc_event posted;
        std::uint32_t offered = 0;
        std::deque<int> reference_frames;  // the frames of the images the reference has entered
        std::uint64_t cycle = 0;
        bool evaluated = false, acted = false;
        Probe line, frame, keypoints, stall;
        std::uint64_t keypoint_count = 0;
        std::vector<CosimEvent> cycle_events;
        CosimComparison comparison;
    };

    void stream(int lane, StreamTransfer& t, sc_core::sc_time& delay);
    void step(int lane);
    void step_0() { step(0); }
    void step_1() { step(1); }
    void end_of_simulation() override;
    void flush(Lane& lane);

    int acquire(int lane, int frame, int camera) override;
    void emitted(int lane, std::uint64_t cycle, bool close, const Feature& f) override;
    void reference_write(tlm::tlm_generic_payload& p, sc_core::sc_time& delay);

    int width_;
    std::int64_t threshold_;  // det(H) units, as the RTL's threshold input
    int det_frac_bits_;       // of the observation port's det(H)
    const Clock& pl_;
    const ClockTick& clock_;
    MultiBuffer& mb_;
    Stats& stats_;
    Activity& activity_;
    std::vector<std::unique_ptr<Lane>> lanes_;
    std::uint64_t rows_ = 0;

    Stats reference_stats_;
    Tracer reference_tracer_;
    tlm_utils::simple_target_socket<FeatureExtractorRtl> reference_fe2mb_;
    std::unique_ptr<FeatureExtractor> reference_;
};

}  // namespace binofeat::model
