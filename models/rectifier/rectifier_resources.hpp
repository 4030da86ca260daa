// The rectifier's FPGA resources (plain C++, no SystemC; docs/resources.md).
#pragma once

#include "common/resources.hpp"
#include "rectifier/rectifier_config.hpp"

namespace binofeat::model {

// The rectifier, row "rectifier": per lane (`lanes`, one per extractor) the line buffer in four
// banks, the bilinear interpolator and the beat-to-pixel gearbox, and with a real calibration
// the LUT FIFO (`lut_ddr`); the frame read engine on the HP `port` (and the LUT engine), or
// with `lut_bram` the `cameras` tables on chip. `width` x `height` is the image.
BlockCost rectifier_resources(const RectifierConfig& cfg, int width, int height, int lanes,
                              int cameras, const AxiPortShape& port);

}  // namespace binofeat::model
