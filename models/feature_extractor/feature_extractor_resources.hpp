// The feature extractor's FPGA resources (plain C++, no SystemC; docs/resources.md), in the
// two rows of the paper's Table 1: the detector and the descriptor.
#pragma once

#include "algorithm/feature.hpp"
#include "common/resources.hpp"
#include "feature_extractor/feature_extractor_config.hpp"

namespace binofeat::model {

// Row "feature_extractor.detector": `cfg.count` datapaths of 8 Hessian cores with their column
// taps on the integral window, the 3x3x3 non-maximum suppression and the key-point flag FIFO.
// The words are sized by the image (`width` x `height`) and the fixed-point format and
// constants of `algorithm` (algo.*).
BlockCost detector_resources(const FeatureExtractorConfig& cfg, int width, int height,
                             const ExtractorParams& algorithm);
// Row "feature_extractor.descriptor": `cfg.count` datapaths of the integrator and the shared
// integral line memory, the averaging filter, the window of smoothed samples at the BRIEF
// pattern's taps, the 128 compares and the record output (x and y of `coordinate_bits`,
// soc.coordinate_bits).
BlockCost descriptor_resources(const FeatureExtractorConfig& cfg, int width, int height,
                               int coordinate_bits, const ExtractorParams& algorithm);

}  // namespace binofeat::model
