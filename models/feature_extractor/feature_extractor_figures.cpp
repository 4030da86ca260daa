// The feature extractor's own figures in stats.json (models/common/figures.hpp).
#include "common/figures.hpp"
#include "feature_extractor_config.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const FeatureExtractorConfig&) {
    registry.add("stages.feature_extractor.stalled_cycles.multi_buffer", "cycles",
                 "waited for a free multi-buffer section", "feature_extractor");
}

}  // namespace binofeat::model
