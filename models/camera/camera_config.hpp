// The configuration of the DVP camera: mode, pixel clock, blanking, rate limit, exposure
// (docs/parameters.md).
#pragma once

#include <string>

#include "common/registration.hpp"

namespace binofeat::model {

struct CameraConfig {
    std::string mode = "trigger";  // or "free_running"
    double pclk_mhz = 96;          // DVP pixel clock
    int pixels_per_clock = 1;      // 8-bit pixels per PCLK (2: a 16-bit DVP bus)
    int hblank = 16;               // pclk cycles of horizontal blanking per line
    int vblank = 10;               // blank lines per frame (at least)
    double fps = 0;            // sensor's frame-rate limit; 0: as fast as pclk and blanking allow
    double exposure_us = 100;  // trigger mode: trigger to the frame's VSYNC
    // Trigger mode: the sensor exposes the next frame while it reads out the previous one
    // (false: only once the previous frame's last pixel has left).
    bool overlapped_exposure = true;
    bool triggered() const { return mode == "trigger"; }
};

// Binds the fields to the `camera.*` parameters.
void register_params(ParamTable& t, CameraConfig& c);
// Describes the block's own figures of stats.json (camera_figures.cpp).
void register_figures(FigureRegistry& registry, const CameraConfig& c);

}  // namespace binofeat::model
