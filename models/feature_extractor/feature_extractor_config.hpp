// The configuration of the feature extractor: how many, and the pipeline depth after the window
// (docs/parameters.md).
#pragma once

#include <string>

#include "common/registration.hpp"

namespace binofeat::model {

struct FeatureExtractorConfig {
    int pipeline_cycles = 9;  // the RTL's: integral .. record stage (docs/rtl.md)
    int count = 1;            // extractors: 1 (left then right) or 2 (one per camera)
    // "tlm": the C++ model; "rtl": the verilated rtl/feature_extractor/ drives the SoC, the C++
    // model runs beside it and the two are compared cycle by cycle (docs/rtl.md).
    std::string implementation = "tlm";
    bool rtl_injected_stage = false;  // test only: the RTL with one more output register
};

// Binds the fields to the `feature_extractor.*` parameters.
void register_params(ParamTable& t, FeatureExtractorConfig& c);
// Describes the block's own figures of stats.json (feature_extractor_figures.cpp).
void register_figures(FigureRegistry& registry, const FeatureExtractorConfig& c);

}  // namespace binofeat::model
