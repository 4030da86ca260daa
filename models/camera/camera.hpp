// A DVP camera: sensor timing with pixel clock, HREF per line and VSYNC per frame, 8-bit data.
// It pulses VSYNC (a Vsync transfer of the stream protocol), then sends each line to its
// capture block. It cannot be stalled: DVP has no back-pressure. Free
// running, a frame starts every frame period. In trigger (snapshot) mode the camera records the
// time of each trigger; frame n is exposed from the n-th trigger (at the earliest when the
// sensor is enabled and, since the pixels integrate one frame at a time, when frame n-1's
// exposure has ended at its VSYNC) and starts `exposure_us` later, but never sooner than a frame
// period after frame n-1. With `overlapped_exposure=false` the sensor cannot expose while it
// reads out: the exposure starts at the earliest when frame n-1's last pixel has left.
// Frame n shows input frame n; at the end of a finite input (files, a video) the camera stops.
#pragma once

#include <deque>
#include <functional>
#include <systemc>
#include <tlm>

#include "camera_config.hpp"
#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/stream.hpp"
#include "common/tracer.hpp"
#include "io/frame_source.hpp"

namespace binofeat::model {

class Camera : public sc_core::sc_module {
  public:
    StreamInitiatorSocket cam2cap;  // DVP

    Camera(sc_core::sc_module_name name, int index, const CameraConfig& cfg, int width, int height,
           FrameSource& source, Stats& stats, Tracer& tracer);
    // The sensor-enable line: the camera starts its first frame at the next pixel-clock edge.
    void enable() { enable_.notify(sc_core::SC_ZERO_TIME); }
    // The trigger line (trigger mode): one more frame to take, exposed from the pixel-clock
    // edge at or after now.
    void trigger() {
        triggers_.push_back(pclk_.now_edge());
        triggered_.notify(sc_core::SC_ZERO_TIME);
    }
    // Called with the number of frames sent when the input has no more.
    std::function<void(int)> on_input_end;
    // Pixel clocks from one VSYNC to the next.
    std::uint64_t frame_period_pclk() const { return frame_period_; }

  private:
    void run();
    void send(StreamTransfer& t);

    int index_;
    int width_, height_;
    Clock pclk_;
    std::uint64_t active_pclk_, line_period_, frame_period_;  // pclk cycles
    std::uint64_t readout_pclk_;    // from VSYNC to the end of the frame's last pixel
    sc_core::sc_time beat_period_;  // one pixel
    FrameSource& source_;
    bool trigger_mode_;
    bool overlapped_exposure_;
    std::uint64_t exposure_pclk_;
    std::deque<std::uint64_t> triggers_;  // pclk edges of the triggers not yet taken
    sc_core::sc_event enable_, triggered_;
    Activity& activity_;
    Probe vsync_, href_, line_, frame_;
};

}  // namespace binofeat::model
