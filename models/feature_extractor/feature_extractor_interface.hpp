// What the SoC needs of a feature extractor, whichever implementation it builds: the
// transaction-level FeatureExtractor or its cycle-level twin FeatureExtractorCycle (check mode).
// make_feature_extractor() (feature_extractor_factory.hpp) chooses one and connects its input.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <tlm>

namespace binofeat::model {

class FeatureExtractorInterface {
  public:
    virtual ~FeatureExtractorInterface() = default;
    // The initiator of the writes into the multi buffer (its fe2mb port).
    virtual tlm::tlm_initiator_socket<>& fe2mb_socket() = 0;
    // Rows whose key points came from the worker threads' expected images, and all rows (a
    // simulator figure); an implementation that takes none from the workers counts none.
    virtual std::uint64_t rows_expected() const = 0;
    virtual std::uint64_t rows() const = 0;
    // The RTL co-simulation's comparison with the TLM model (null for the C++ models).
    virtual nlohmann::ordered_json cosim_json() const { return nullptr; }
    // The RTL's own signals into a VCD at `vcd_path` (false for the C++ models: nothing written).
    virtual bool trace_rtl(const std::string& /*vcd_path*/) { return false; }
};

}  // namespace binofeat::model
