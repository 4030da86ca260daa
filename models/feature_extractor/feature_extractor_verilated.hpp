// The verilated feature extractor (rtl/feature_extractor/, Verilator's C++ model of one lane)
// behind one interface, whichever image size it was verilated for: the co-simulation's wrapper
// (feature_extractor_rtl.hpp) drives it one PL clock cycle at a time. cmake/rtl.cmake builds the
// models (cmake/rtl_models.cmake lists them); without Verilator there is none.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algorithm/feature.hpp"

namespace binofeat::model {

struct VerilatedFeatureOutputs {
    bool record_valid = false;
    Feature record;        // x, y, descriptor and scale (the record's and the observation port's)
    std::int64_t det = 0;  // det(H) at the scale, from the observation port (fixed point)
    bool image_done = false;
};

struct VerilatedFeatureParameters {
    int width = 640, height = 480, integral_bits = 28;
    bool injected_stage = false;  // -DBINOFEAT_INJECT_EXTRA_STAGE: one more output register
    // The record's x and y: the RTL's are the paper's 10 bits (no parameter of rtl/).
    int coordinate_bits = kPaperCoordinateBits;
    bool operator==(const VerilatedFeatureParameters& o) const {
        return width == o.width && height == o.height && integral_bits == o.integral_bits &&
               injected_stage == o.injected_stage && coordinate_bits == o.coordinate_bits;
    }
};

class VerilatedFeatureExtractor {
  public:
    virtual ~VerilatedFeatureExtractor() = default;
    // This cycle's input beat (valid, pixel, first of an image) and the threshold in det(H)
    // units; the registered outputs of this cycle.
    virtual VerilatedFeatureOutputs settle(bool valid, std::uint8_t pixel, bool first,
                                           std::int64_t threshold) = 0;
    virtual void edge() = 0;  // the rising edge: the registers take this cycle's inputs
    virtual void trace(const std::string& vcd_path) = 0;
    virtual void dump(std::uint64_t ps) = 0;
};

std::vector<VerilatedFeatureParameters> verilated_feature_models();
// "" if this build has a model with `p`, else the one-line reason.
std::string verilated_feature_problem(const VerilatedFeatureParameters& p);
std::unique_ptr<VerilatedFeatureExtractor> make_verilated_feature_extractor(
    const VerilatedFeatureParameters& p);

}  // namespace binofeat::model
