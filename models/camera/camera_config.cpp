#include "camera_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, CameraConfig& c) {
    t.add("camera.mode", &c.mode, {"trigger", "free_running"},
          "trigger: the capture starts each frame when a bank is free; free_running: the sensor "
          "streams at its own rate");
    t.add("camera.pixels_per_clock", &c.pixels_per_clock, 1, 2, "pixels",
          "8-bit grey pixels per PCLK (2: a 16-bit DVP data bus)");
    t.add("camera.exposure_us", &c.exposure_us, 0, 1e7, "us",
          "trigger mode: from the trigger to the frame's VSYNC");
    t.add("camera.overlapped_exposure", &c.overlapped_exposure,
          "trigger mode: true: a frame is exposed while the previous one is read out (frame n "
          "starts exposure_us after the later of its trigger and frame n-1's start, not before "
          "frame n-1's start + the frame period); false: the exposure starts only once frame "
          "n-1's last pixel has been read out");
    t.add("camera.pclk_mhz", &c.pclk_mhz, 1, 1000, "MHz", "DVP pixel clock");
    t.add("camera.hblank", &c.hblank, 0, 100000, "pclk", "horizontal blanking per line");
    t.add("camera.vblank", &c.vblank, 0, 100000, "lines", "vertical blanking per frame");
    t.add("camera.fps", &c.fps, 0, 100000, "fps",
          "sensor frame-rate limit; 0: as fast as pclk and blanking allow (a faster limit is an "
          "error)");
}

}  // namespace binofeat::model
