// The configuration of the feature extractor: how many, and the pipeline depth after the window
// (docs/parameters.md).
#pragma once

#include "common/registration.hpp"

namespace binofeat::model {

struct FeatureExtractorConfig {
    int pipeline_cycles = 20;  // Hessian cores + NMS + compare pipeline depth
    int count = 1;             // extractors: 1 (left then right) or 2 (one per camera)
};

// Binds the fields to the `feature_extractor.*` parameters.
void register_params(ParamTable& t, FeatureExtractorConfig& c);
// Describes the block's own figures of stats.json (feature_extractor_figures.cpp).
void register_figures(FigureRegistry& registry, const FeatureExtractorConfig& c);

}  // namespace binofeat::model
