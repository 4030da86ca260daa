// The configuration of the rectifier: line buffer, calibration, LUT format and where the LUT lives
// (docs/parameters.md).
#pragma once

#include <string>

#include "common/registration.hpp"

namespace binofeat::model {

struct RectifierConfig {
    int line_buffer_lines = 48;   // source rows the rectifier holds
    std::string calib;            // OpenCV stereo calibration; empty: identity maps
    int frac_bits = 4;            // LUT fraction bits
    std::string map = "lut_ddr";  // where a real map's LUT lives: "lut_ddr" or "lut_bram"
    int lut_fifo_rows = 4;        // lut_ddr: LUT rows fetched ahead of the output engine
};

// Binds the fields to the `rectifier.*` parameters.
void register_params(ParamTable& t, RectifierConfig& c);
// Describes the block's own figures of stats.json (rectifier_figures.cpp).
void register_figures(FigureRegistry& registry, const RectifierConfig& c);

}  // namespace binofeat::model
