#include "feature_extractor_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, FeatureExtractorConfig& c) {
    t.add("feature_extractor.count", &c.count, 1, 2, "extractors",
          "1: one extractor takes the left then the right image; 2: one per camera, in parallel");
    t.add("feature_extractor.pipeline_cycles", &c.pipeline_cycles, 0, 100000, "cycles",
          "feature extractor pipeline depth after the window that completes a key point");
    t.add("feature_extractor.implementation", &c.implementation, {"tlm", "rtl"},
          "tlm: the C++ model; rtl: the verilated RTL in the SoC, compared with the C++ model "
          "cycle by cycle (stats.json cosim)");
    t.add("feature_extractor.rtl_injected_stage", &c.rtl_injected_stage,
          "test only: with implementation=rtl, the RTL verilated with one more output register "
          "(the comparison must catch it)");
}

}  // namespace binofeat::model
