// The feature extractor (Figure 3) as a timed shell around the golden streaming Extractor.
// It takes one pixel per clock from its AXI4-Stream input; each row goes through
// Extractor::push_row, and a key point leaves for the multi buffer `pipeline_cycles` after the
// pixel that completes its windows (28 rows and 28 columns after the key point) has entered.
// The pipeline drains while the next image enters. At start of image it waits for a free
// multi-buffer section (stall).
//
// `feature_extractor.count = 2` instantiates the datapath twice (two lanes, left and right), each
// with its own window buffers, input and output; `feature_extractor.count = 1` is the paper's
// single extractor, which takes the left and then the right image.
//
// With `expected` set (binofeat-sim --threads N > 1), worker threads have already run the
// Extractor on the frames as they should arrive (src/io/frame_work.hpp): while every row of an
// image equals the expected one byte for byte, the lane takes that row's key points from there;
// at the first row that differs (lost lines, an overwritten bank), it feeds its own Extractor
// the rows before (they were the expected ones) and goes on as without. Either way the key points
// are the Extractor's on the rows that arrived.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <deque>
#include <functional>
#include <memory>
#include <systemc>
#include <tlm>

#include "algorithm/extractor.hpp"
#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/stream.hpp"
#include "common/tracer.hpp"
#include "feature_extractor/feature_extractor_interface.hpp"
#include "feature_extractor_config.hpp"
#include "io/frame_work.hpp"
#include "multi_buffer/multi_buffer.hpp"

namespace binofeat::model {

// What a FeatureExtractor run as a shadow (the RTL co-simulation's TLM reference,
// feature_extractor_rtl.hpp) gets instead of the multi buffer's sections: the section the RTL's
// side already acquired for the image. Its fe2mb writes go to the wrapper, not to the SoC.
class FeatureExtractorShadowSides {
  public:
    virtual ~FeatureExtractorShadowSides() = default;
    virtual int acquire(int lane, int frame, int camera) = 0;
    // A record stored or a section closed, with the cycle the model gives it: its pipeline's
    // output cycle (the write itself may come later: a row's key points are known once the
    // row has entered, and no reader sees a section before its close).
    virtual void emitted(int lane, std::uint64_t cycle, bool close, const Feature& f) = 0;
};

class FeatureExtractor : public sc_core::sc_module, public FeatureExtractorInterface {
  public:
    tlm_utils::simple_initiator_socket<FeatureExtractor> fe2mb;  // the multi buffer's write port
    StreamTargetSocket<FeatureExtractor>& rect2fe(int lane) {
        return *lanes_[static_cast<std::size_t>(lane)]->in;
    }

    // `algorithm`: the detector's and descriptor's parameters (algo.*) for `width` x `height`
    // images; the key points go into `mb`'s sections (as many as a section holds).
    // `shadow`: run as a shadow (above).
    FeatureExtractor(sc_core::sc_module_name name, const FeatureExtractorConfig& cfg, int width,
                     int height, const ExtractorParams& algorithm, const Clock& pl, MultiBuffer& mb,
                     Stats& stats, Tracer& tracer, FeatureExtractorShadowSides* shadow = nullptr);
    int lanes() const { return static_cast<int>(lanes_.size()); }
    // What the worker threads expect camera c's camera frame n to give (nullptr: not known).
    std::function<std::shared_ptr<const ExpectedImage>(int camera, int camera_frame)> expected;
    // Rows whose key points came from the expected image, and all rows (simulator figures).
    std::uint64_t rows_expected() const override;
    std::uint64_t rows() const override;
    tlm::tlm_initiator_socket<>& fe2mb_socket() override { return fe2mb; }

  private:
    struct Out {
        std::uint64_t cycle;
        int section;
        bool close;
        Feature f;
    };
    struct Lane {
        Lane(int width, int height, const ExtractorParams& p) : extractor(width, height, p) {}
        std::unique_ptr<StreamTargetSocket<FeatureExtractor>> in;
        CheckedExtractor extractor;
        std::vector<std::uint8_t> row;
        std::vector<Feature> found;
        std::deque<Out> out;
        sc_core::sc_event posted;
        int section = -1;
        std::uint64_t row_start = 0, image_start = 0;
        Probe line, frame, keypoints, stall;
        std::uint64_t keypoint_count = 0;
    };
    void stream(int lane, StreamTransfer& t, sc_core::sc_time& delay);
    void output(int lane);
    void output_0() { output(0); }
    void output_1() { output(1); }

    FeatureExtractorConfig cfg_;
    int width_;
    const Clock& pl_;
    MultiBuffer& mb_;
    Stats& stats_;
    std::vector<std::unique_ptr<Lane>> lanes_;
    Activity& activity_;
    FeatureExtractorShadowSides* shadow_;
};

}  // namespace binofeat::model
