// A build without Verilator has no verilated feature extractor (the configuration check says so
// before any is asked for).
#include "feature_extractor/feature_extractor_verilated.hpp"

namespace binofeat::model {

std::unique_ptr<VerilatedFeatureExtractor> make_verilated_feature_extractor(
    const VerilatedFeatureParameters&) {
    return nullptr;
}

}  // namespace binofeat::model
