// The capture's own figures in stats.json (models/common/figures.hpp).
#include "capture_config.hpp"
#include "common/figures.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const CaptureConfig&) {
    registry.add("counters.capture_<side>.frames_aborted", "frames",
                 "camera frames the capture gave up for a line its full line FIFO could not take",
                 "capture");
    registry.add("counters.capture_<side>.lost_lines", "lines",
                 "lines of aborted frames that were not written to DDR", "capture");
    registry.add_buffer("buffers.capture_<side>.fifo", "lines",
                        "the line FIFO between the DVP and the AXI writer", "capture");
}

}  // namespace binofeat::model
