// The rectifier with its transaction-level output engine (rectifier_base.hpp has the block):
// per lane, one thread that waits until a row's source rows (and, with the map in DDR, its LUT
// entries) are there and the previous row has left, then sends the rectified row as one
// AXI4-Stream transfer of `width` beats, one per clock (rect2fe; with two lanes rect2fe_L and
// rect2fe_R). The call returns when the extractor has taken the beats; only an image's first
// beat can stall (the extractor waits for a multi-buffer section).
#pragma once

#include <memory>
#include <vector>

#include "rectifier/rectifier_base.hpp"

namespace binofeat::model {

class Rectifier : public RectifierBase {
  public:
    // One AXI4-Stream output per lane.
    StreamInitiatorSocket& rect2fe(int lane) { return *rect2fe_[static_cast<std::size_t>(lane)]; }
    StreamOutput output(int lane) override { return &rect2fe(lane); }

    // The facts of the rest of the SoC: the image size, the cameras, the lanes (one per
    // feature extractor, feature_extractor.count) and the HP port it reads through.
    Rectifier(sc_core::sc_module_name name, const RectifierConfig& cfg, int width, int height,
              int cameras, int lanes, const AxiPort& port, const Clock& pl, const AddressMap& map,
              FrameBuffers& buffers, const RectifyMap* maps[2], Stats& stats, Tracer& tracer);

  private:
    void writer(int lane);
    void writer_0() { writer(0); }
    void writer_1() { writer(1); }
    // Waits until row y's source rows and LUT entries are there.
    void wait_for_row(Lane& lane, const Job& job, int y);
    // Sends row y of the job's image, `row`; returns when the extractor has taken it.
    void send_row(StreamInitiatorSocket& out, const Job& job, int y, std::uint8_t* row);

    std::vector<std::unique_ptr<StreamInitiatorSocket>> rect2fe_;
};

}  // namespace binofeat::model
