// The feature extractor (Figure 3) as a timed shell around the golden streaming Extractor.
// It takes one pixel per clock from rect2fe; each row goes through Extractor::push_row, and a
// key point leaves for the multi buffer `pipeline_cycles` after the pixel that completes its
// windows (28 rows and 28 columns after the key point) has entered. The pipeline drains while
// the next image enters. At start of image it waits for a free multi-buffer section (stall).
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <deque>
#include <memory>
#include <systemc>
#include <tlm>

#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "config.hpp"
#include "extractor.hpp"
#include "multi_buffer.hpp"

namespace binofeat::model {

class FeatureExtractor : public sc_core::sc_module {
  public:
    tlm_utils::simple_target_socket<FeatureExtractor> rect2fe;
    tlm_utils::simple_initiator_socket<FeatureExtractor> fe2mb;

    FeatureExtractor(sc_core::sc_module_name name, const SocConfig& cfg, const Clock& pl,
                     MultiBuffer& mb, Stats& stats, Tracer& tracer);

  private:
    struct Out {
        std::uint64_t cycle;
        int section;
        bool close;
        Feature f;
    };
    void stream(tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    void output();

    const SocConfig& cfg_;
    const Clock& pl_;
    MultiBuffer& mb_;
    Stats& stats_;
    Extractor extractor_;
    std::vector<std::uint8_t> row_;
    std::vector<Feature> found_;
    std::deque<Out> out_;
    sc_core::sc_event posted_;
    int section_ = -1;
    std::uint64_t row_start_ = 0, image_start_ = 0;
    Activity& activity_;
    Probe line_, frame_, keypoints_, stall_;
    std::uint64_t keypoint_count_ = 0;
};

}  // namespace binofeat::model
