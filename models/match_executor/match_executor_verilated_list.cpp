// Which verilated match executors this build has (cmake/rtl.cmake generates the list; it is
// empty without Verilator). No Verilator code: the configuration is checked against it.
#include "match_executor_verilated_list.hpp"  // generated: BINOFEAT_VERILATED_MODELS

#include "match_executor/match_executor_verilated.hpp"

namespace binofeat::model {

std::vector<VerilatedMatchParameters> verilated_match_models() {
    std::vector<VerilatedMatchParameters> models;
#define X(name, cores, latency, clear, records, injected) \
    models.push_back({cores, latency, clear, records, injected});
    BINOFEAT_VERILATED_MODELS
#undef X
    return models;
}

std::string verilated_match_problem(const VerilatedMatchParameters& p) {
    const std::vector<VerilatedMatchParameters> models = verilated_match_models();
    if (models.empty()) {
        return "match_executor.implementation=rtl: this build has no verilated RTL (built without "
               "Verilator "
               "or sanitized; bash scripts/setup.sh installs Verilator)";
    }
    if (p.coordinate_bits != kPaperCoordinateBits) {
        return "match_executor.implementation=rtl: the RTL's records have 10-bit coordinates, not "
               "soc.coordinate_bits=" +
               std::to_string(p.coordinate_bits) +
               " (every verilated match executor of cmake/rtl_models.cmake has them)";
    }
    auto text = [](const VerilatedMatchParameters& m) {
        return "cores " + std::to_string(m.cores) + ", core_latency " +
               std::to_string(m.core_latency) + ", clear_cycles " + std::to_string(m.clear_cycles) +
               ", algo.max_records " + std::to_string(m.section_records) +
               (m.injected_stage ? " (injected stage)" : "");
    };
    std::string built;
    for (const VerilatedMatchParameters& m : models) {
        if (m == p) return "";
        built += (built.empty() ? "" : "; ") + text(m);
    }
    return "match_executor.implementation=rtl: no verilated match executor with " + text(p) +
           " (this build has: " + built + "; cmake/rtl_models.cmake lists them)";
}

}  // namespace binofeat::model
