#include "feature_extractor/feature_extractor_factory.hpp"

#include <stdexcept>
#include <variant>
#include <vector>

#include "feature_extractor/feature_extractor.hpp"
#include "feature_extractor/feature_extractor_cycle.hpp"
#include "feature_extractor/feature_extractor_rtl.hpp"
#include "feature_extractor/feature_extractor_verilated.hpp"

namespace binofeat::model {

std::unique_ptr<FeatureExtractorInterface> make_feature_extractor(
    sc_core::sc_module_name name, const FeatureExtractorConfig& cfg, int width, int height,
    const ExtractorParams& algorithm, const Clock& pl, const ClockTick* twin_clock,
    RectifierBase& input, MultiBuffer& mb, Stats& stats, Tracer& tracer, ExpectedImages expected,
    const ClockTick* rtl_clock) {
    // std::get throws std::bad_variant_access if the rectifier is not of the same level.
    if (cfg.implementation == "rtl") {
        const VerilatedFeatureParameters p{width, height, algorithm.fx.integral_bits,
                                           cfg.rtl_injected_stage};
        std::vector<std::unique_ptr<VerilatedFeatureExtractor>> models;
        for (int l = 0; l < cfg.count; ++l) {
            models.push_back(make_verilated_feature_extractor(p));
            // The configuration's check (validate) refused a missing model already.
            if (!models.back() || rtl_clock == nullptr)
                throw std::logic_error(verilated_feature_problem(p));
        }
        auto fe = std::make_unique<FeatureExtractorRtl>(name, cfg, width, height, algorithm,
                                                        std::move(models), pl, *rtl_clock, mb,
                                                        stats, tracer);
        for (int l = 0; l < input.lanes(); ++l)
            std::get<StreamInitiatorSocket*>(input.output(l))->bind(fe->rect2fe(l));
        return fe;
    }
    if (twin_clock == nullptr) {
        auto fe = std::make_unique<FeatureExtractor>(name, cfg, width, height, algorithm, pl, mb,
                                                     stats, tracer);
        for (int l = 0; l < input.lanes(); ++l)
            std::get<StreamInitiatorSocket*>(input.output(l))->bind(fe->rect2fe(l));
        fe->expected = std::move(expected);
        return fe;
    }
    std::vector<StreamWires*> wires;
    for (int l = 0; l < input.lanes(); ++l)
        wires.push_back(std::get<StreamWires*>(input.output(l)));
    return std::make_unique<FeatureExtractorCycle>(name, cfg, width, height, algorithm, pl,
                                                   *twin_clock, wires, mb, stats, tracer);
}

}  // namespace binofeat::model
