// The capture block's FPGA resources (plain C++, no SystemC; docs/resources.md).
#pragma once

#include <string>

#include "capture/capture_config.hpp"
#include "common/resources.hpp"

namespace binofeat::model {

// One capture block, row "capture_<side>": the DVP pin registers, the dual-clock line FIFO of
// `cfg.fifo_lines` lines of `width` pixels, the pixel and line counters (`width`, `height`),
// the pixel packer into beats of the HP `port` and the AXI4 write master on it.
BlockCost capture_resources(const CaptureConfig& cfg, const std::string& side, int width,
                            int height, const AxiPortShape& port);

}  // namespace binofeat::model
