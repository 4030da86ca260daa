#include "camera/camera.hpp"

#include <algorithm>
#include <cmath>

#include "common/stream.hpp"
#include "io/params.hpp"

namespace binofeat::model {

Camera::Camera(sc_core::sc_module_name name, int index, const CameraConfig& cfg, int width,
               int height, FrameSource& source, Stats& stats, Tracer& tracer)
    : sc_module(name),
      cam2cap("cam2cap"),
      index_(index),
      width_(width),
      height_(height),
      pclk_(cfg.pclk_mhz),
      source_(source),
      trigger_mode_(cfg.triggered()),
      overlapped_exposure_(cfg.overlapped_exposure),
      exposure_pclk_(static_cast<std::uint64_t>(std::llround(cfg.exposure_us * cfg.pclk_mhz))),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))) {
    const int ppc = cfg.pixels_per_clock;
    active_pclk_ = static_cast<std::uint64_t>((width + ppc - 1) / ppc);
    beat_period_ = pclk_.period() / static_cast<double>(ppc);
    line_period_ = active_pclk_ + static_cast<std::uint64_t>(cfg.hblank);
    frame_period_ = line_period_ * static_cast<std::uint64_t>(height + cfg.vblank);
    readout_pclk_ = line_period_ * static_cast<std::uint64_t>(height - 1) + active_pclk_;
    if (cfg.fps > 0) {
        const auto wanted = static_cast<std::uint64_t>(std::llround(cfg.pclk_mhz * 1e6 / cfg.fps));
        if (wanted < frame_period_) {
            throw ParamError("camera.fps=" + std::to_string(cfg.fps) +
                             " is faster than the pixel clock and blanking allow (" +
                             std::to_string(cfg.pclk_mhz * 1e6 / frame_period_) + " fps)");
        }
        frame_period_ = wanted;
    }
    vsync_ = tracer.probe(basename(), "vsync", 1);
    href_ = tracer.probe(basename(), "href", 1);
    line_ = tracer.probe(basename(), "line", line_probe_bits(height));
    frame_ = tracer.probe(basename(), "frame", 16);
    SC_HAS_PROCESS(Camera);
    SC_THREAD(run);
}

void Camera::send(StreamTransfer& t) {
    t.status = StreamTransfer::Status::Incomplete;
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    cam2cap->b_transport(t, delay);
    if (!t.ok()) SC_REPORT_ERROR(name(), "the capture block refused a DVP transfer");
}

void Camera::run() {
    sc_core::wait(enable_);
    std::uint64_t t0 = pclk_.now_edge();
    // Trigger mode: the first edge at which the pixels may start integrating the next frame.
    std::uint64_t exposable = t0;
    for (int n = 0;; ++n) {
        if (!source_.has_frame(n)) {
            if (on_input_end) on_input_end(n);
            return;
        }
        if (trigger_mode_) {
            while (triggers_.empty()) sc_core::wait(triggered_);
            const std::uint64_t exposure_start = std::max(triggers_.front(), exposable);
            triggers_.pop_front();
            const std::uint64_t earliest = n > 0 ? t0 + frame_period_ : t0;
            t0 = std::max(earliest, exposure_start + exposure_pclk_);
            // The exposure ends at VSYNC; the next may begin then, or only once this frame's
            // last pixel has been read out.
            exposable = overlapped_exposure_ ? t0 : t0 + readout_pclk_;
        } else if (n > 0) {
            t0 += frame_period_;
        }
        pclk_.wait_until(t0);
        frame_.set(static_cast<std::uint64_t>(n));
        vsync_.set(1);
        vsync_.set(0, pclk_.at(t0 + line_period_));
        StreamTransfer vs;
        vs.kind = StreamTransfer::Kind::Vsync;
        vs.frame = n;
        vs.camera = index_;
        vs.beat_period = beat_period_;
        send(vs);
        const ImageU8* img = vs.wanted ? &source_.frame(index_, n) : nullptr;
        // The sensor is busy for a frame period with each frame the SoC takes.
        if (vs.wanted) activity_.add(pclk_.at(t0), pclk_.at(t0 + frame_period_));
        for (int y = 0; y < height_; ++y) {
            const std::uint64_t ls = t0 + static_cast<std::uint64_t>(y) * line_period_;
            pclk_.wait_until(ls);
            line_.set(static_cast<std::uint64_t>(y));
            href_.set(1);
            href_.set(0, pclk_.at(ls + active_pclk_));
            const std::uint8_t* row = img ? img->row(y) : nullptr;
            StreamTransfer le;
            le.frame = n;
            le.camera = index_;
            le.line = y;
            le.beat_period = beat_period_;
            le.eol = true;
            le.eof = y == height_ - 1;
            le.data = row;
            le.beats = static_cast<unsigned>(width_);
            send(le);
            // The next line leaves the sensor a line period from now: its bytes are fetched
            // into the cache meanwhile (simulation speed only).
            if (img && y + 1 < height_) prefetch(img->row(y + 1), static_cast<std::size_t>(width_));
        }
    }
}

}  // namespace binofeat::model
