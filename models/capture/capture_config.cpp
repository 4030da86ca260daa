#include "capture_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, CaptureConfig& c) {
    t.add("capture.fifo_lines", &c.fifo_lines, 1, 1024, "lines", "line FIFO of each capture block");
    t.add("capture.cdc_cycles", &c.cdc_cycles, 0, 100, "cycles",
          "clock-domain crossing from pclk into the PL");
}

}  // namespace binofeat::model
