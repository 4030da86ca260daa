// The rectifier's own figures in stats.json (models/common/figures.hpp).
#include "common/figures.hpp"
#include "rectifier_config.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const RectifierConfig&) {
    registry.add("counters.rectifier.lut_bytes_read", "bytes",
                 "LUT bytes the LUT engine read from DDR (rectifier.map=lut_ddr)", "rectifier");
    registry.add("counters.rectifier.lut_wait_cycles", "cycles",
                 "cycles the output engine waited for a LUT row", "rectifier");
    registry.add("rectifier_map.map", "",
                 "where the rectification map lives: identity, lut_ddr or lut_bram", "rectifier");
    registry.add("rectifier_map.lut_entry_bits", "bits", "one LUT entry: src_x and src_y fields",
                 "rectifier");
    registry.add("rectifier_map.lut_bytes_per_camera", "bytes", "one camera's LUT (0 for identity)",
                 "rectifier");
    registry.add("rectifier_map.lut_bytes_read", "bytes", "LUT bytes read from DDR", "rectifier");
    registry.add("rectifier_map.lut_wait_cycles", "cycles",
                 "cycles the output engine waited for a LUT row", "rectifier");
    registry.add("rectifier_map.on_chip_bits", "bits",
                 "on-chip map storage: both tables (lut_bram) or the LUT FIFOs (lut_ddr)",
                 "rectifier");
    registry.add_buffer("buffers.rectifier.line_buffer", "rows",
                        "the line buffer of source rows (one lane)", "rectifier");
    registry.add_buffer("buffers.rectifier.line_buffer_<side>", "rows",
                        "lane <side>'s line buffer (feature_extractor.count=2)", "rectifier");
    registry.add("stages.rectifier.stalled_cycles.line_buffer", "cycles",
                 "the read engine waited for room in a full line buffer", "rectifier");
    registry.add("stages.rectifier.stalled_cycles.feature_extractor", "cycles",
                 "the output engine waited for the feature extractor to take a row", "rectifier");
    registry.add("stages.rectifier.read.busy_cycles", "cycles",
                 "the read and LUT engines (a part of the rectifier) were busy", "rectifier");
    registry.add("stages.rectifier.read.utilisation", "",
                 "the read and LUT engines' busy share of the simulated cycles", "rectifier");
}

}  // namespace binofeat::model
