// The feature extractor as a cycle-level twin (check mode): per lane, one SC_METHOD clocked by
// the PL clock that samples its AXI4-Stream input (a beat moves when TVALID and TREADY were
// high in a cycle) and drives TREADY. At the start of an image TREADY stays low until the
// multi buffer grants a section; inside an image it is always high (one pixel per clock). Each
// completed row goes through the golden Extractor::push_row; a key point is written into its
// section `feature_extractor.pipeline_cycles` after the pixel that completes its windows (or at the
// end of that row if later), and the section is closed `feature_extractor.pipeline_cycles` after
// the image's last pixel, through the multi buffer's write port.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <deque>
#include <memory>
#include <systemc>

#include "algorithm/extractor.hpp"
#include "common/clock.hpp"
#include "common/clock_tick.hpp"
#include "common/stats.hpp"
#include "common/stream_wires.hpp"
#include "common/tracer.hpp"
#include "feature_extractor/feature_extractor_interface.hpp"
#include "feature_extractor_config.hpp"
#include "multi_buffer/multi_buffer.hpp"

namespace binofeat::model {

class FeatureExtractorCycle : public sc_core::sc_module, public FeatureExtractorInterface {
  public:
    tlm_utils::simple_initiator_socket<FeatureExtractorCycle> fe2mb;

    // `inputs[lane]`: the rectifier's stream wires of each lane (feature_extractor.count of them).
    FeatureExtractorCycle(sc_core::sc_module_name name, const FeatureExtractorConfig& cfg,
                          int width, int height, const ExtractorParams& algorithm, const Clock& pl,
                          const ClockTick& clock, std::vector<StreamWires*> inputs, MultiBuffer& mb,
                          Stats& stats, Tracer& tracer);
    tlm::tlm_initiator_socket<>& fe2mb_socket() override { return fe2mb; }
    // The twin extracts every row itself (the worker threads only read ahead); it counts none.
    std::uint64_t rows_expected() const override { return 0; }
    std::uint64_t rows() const override { return 0; }

  private:
    struct Out {
        std::uint64_t cycle;
        int section;
        bool close;
        Feature f;
    };
    struct Lane {
        Lane(int width, int height, const ExtractorParams& p) : extractor(width, height, p) {}
        StreamWires* in = nullptr;
        Extractor extractor;
        std::vector<std::uint8_t> row;
        // The cycle in which each column's beat of the current row moved: a key point is timed
        // from the beat that completes its windows, as it moved (not from the row's start).
        std::vector<std::uint64_t> beat_cycle;
        std::vector<Feature> found;
        std::deque<Out> out;
        bool in_image = false, waiting = false, ready_value = false;
        int section = -1;
        std::uint32_t offered = 0;  // records offered to the current output section
        std::uint64_t row_start = 0, image_start = 0, wait_from = 0;
        Probe line, frame, keypoints, stall, ready;
        std::uint64_t keypoint_count = 0;
    };
    void step(int lane);
    void step_0() { step(0); }
    void step_1() { step(1); }

    FeatureExtractorConfig cfg_;
    int width_;
    const Clock& pl_;
    const ClockTick& clock_;
    MultiBuffer& mb_;
    Stats& stats_;
    std::vector<std::unique_ptr<Lane>> lanes_;
    Activity& activity_;
};

}  // namespace binofeat::model
