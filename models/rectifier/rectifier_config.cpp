#include "rectifier_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, RectifierConfig& c) {
    t.add("rectifier.line_buffer_lines", &c.line_buffer_lines, 1, 1024, "lines",
          "source rows the rectifier's line buffer holds");
    t.add_path("rectifier.calib", &c.calib,
               "stereo calibration file (OpenCV YAML/XML); empty: identity");
    t.add("rectifier.frac_bits", &c.frac_bits, 0, 8, "bits",
          "fraction bits of the rectification LUT");
    t.add("rectifier.map", &c.map, {"lut_ddr", "lut_bram"},
          "a real map's LUT: read from DDR a row ahead of the output, or held on chip");
    t.add("rectifier.lut_fifo_rows", &c.lut_fifo_rows, 1, 1024, "rows",
          "lut_ddr: LUT rows the rectifier fetches ahead of its output");
}

}  // namespace binofeat::model
