// The feature extractor the SoC builds: FeatureExtractor, or with `twin_clock` (the check mode)
// its cycle-level twin FeatureExtractorCycle stepped by that clock, with its input connected to
// the rectifier's output of the same level (its stream sockets, or its stream's signals).
#pragma once

#include <functional>
#include <memory>
#include <systemc>

#include "algorithm/extractor.hpp"
#include "common/clock.hpp"
#include "common/clock_tick.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "feature_extractor/feature_extractor_interface.hpp"
#include "feature_extractor_config.hpp"
#include "io/frame_work.hpp"
#include "multi_buffer/multi_buffer.hpp"
#include "rectifier/rectifier_base.hpp"

namespace binofeat::model {

// The parameters are FeatureExtractor's, and: `input`, the rectifier whose lanes feed the
// extractor's (one per lane); `expected`, FeatureExtractor::expected (the cycle-level twin
// extracts every row itself and takes none).
// With `feature_extractor.implementation=rtl` it builds the verilated RTL (FeatureExtractorRtl)
// stepped by `rtl_clock`, the C++ model beside it as its reference.
std::unique_ptr<FeatureExtractorInterface> make_feature_extractor(
    sc_core::sc_module_name name, const FeatureExtractorConfig& cfg, int width, int height,
    const ExtractorParams& algorithm, const Clock& pl, const ClockTick* twin_clock,
    RectifierBase& input, MultiBuffer& mb, Stats& stats, Tracer& tracer,
    ExpectedImages expected = {}, const ClockTick* rtl_clock = nullptr);

}  // namespace binofeat::model
