// Which verilated feature extractors this build has (cmake/rtl_models.cmake; none without
// Verilator). No Verilator code: the configuration is checked against it.
#include "feature_extractor/feature_extractor_verilated.hpp"
#include "match_executor_verilated_list.hpp"  // generated: BINOFEAT_VERILATED_FEATURE_EXTRACTORS

namespace binofeat::model {

std::vector<VerilatedFeatureParameters> verilated_feature_models() {
    std::vector<VerilatedFeatureParameters> models;
#define X(name, width, height, integral, injected) \
    models.push_back({width, height, integral, injected});
    BINOFEAT_VERILATED_FEATURE_EXTRACTORS
#undef X
    return models;
}

std::string verilated_feature_problem(const VerilatedFeatureParameters& p) {
    const std::vector<VerilatedFeatureParameters> models = verilated_feature_models();
    if (models.empty()) {
        return "feature_extractor.implementation=rtl: this build has no verilated RTL (built "
               "without "
               "Verilator or sanitized; bash scripts/setup.sh installs Verilator)";
    }
    if (p.coordinate_bits != kPaperCoordinateBits) {
        return "feature_extractor.implementation=rtl: the RTL's records have 10-bit coordinates, "
               "not soc.coordinate_bits=" +
               std::to_string(p.coordinate_bits) +
               " (every verilated feature extractor of cmake/rtl_models.cmake has them)";
    }
    auto text = [](const VerilatedFeatureParameters& m) {
        return std::to_string(m.width) + "x" + std::to_string(m.height) + ", algo.integral_bits " +
               std::to_string(m.integral_bits) + (m.injected_stage ? " (injected stage)" : "");
    };
    std::string built;
    for (const VerilatedFeatureParameters& m : models) {
        if (m == p) return "";
        built += (built.empty() ? "" : "; ") + text(m);
    }
    return "feature_extractor.implementation=rtl: no verilated feature extractor for " + text(p) +
           " (this build has: " + built + "; cmake/rtl_models.cmake lists them)";
}

}  // namespace binofeat::model
