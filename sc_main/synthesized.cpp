#include "synthesized.hpp"

#include <map>

#include "synthesized_blocks.hpp"  // generated from synth/*.json: kSynthesizedBlocks

namespace binofeat::model {

namespace {

// The synthesis parameters the run's configuration gives a block, as scripts/synth.sh derives
// them from a configuration file.
std::map<std::string, std::string> rtl_parameters(const std::string& block, const SocConfig& c) {
    const std::string records = std::to_string(c.algo.max_records);
    if (block == "multi_buffer") return {{"SECTION_RECORDS", records}};
    if (block == "feature_extractor") {
        return {{"WIDTH", std::to_string(c.width)},
                {"HEIGHT", std::to_string(c.height)},
                {"INTEGRAL_BITS", std::to_string(c.algo.extractor.fx.integral_bits)}};
    }
    if (block == "match_executor") {
        return {{"CORES", std::to_string(c.match_executor.cores)},
                {"SECTION_RECORDS", records},
                {"CORE_LATENCY", std::to_string(c.match_executor.core_latency)},
                {"CLEAR_CYCLES", std::to_string(c.match_executor.clear_cycles)},
                {"RATIO_TEST", c.algo.match.ratio_percent > 0 ? "1" : "0"},
                {"LEFT_RIGHT_CHECK", c.algo.match.left_right ? "1" : "0"}};
    }
    return {};
}

}  // namespace

std::vector<std::string> synthesized_blocks() {
    std::vector<std::string> names;
    for (const auto& entry : kSynthesizedBlocks) names.emplace_back(entry.first);
    return names;
}

nlohmann::ordered_json synthesized_figures(const std::string& block, const SocConfig& c) {
    for (const auto& [name, text] : kSynthesizedBlocks) {
        if (name != block) continue;
        const nlohmann::json yosys = nlohmann::json::parse(text);
        std::map<std::string, std::string> synthesized;
        for (const auto& [key, value] : yosys["parameters"].items())
            synthesized[key] = value.get<std::string>();
        nlohmann::ordered_json j;
        j["lut"] = yosys["lut_logic"];
        j["lutram"] = yosys["lut_memory"];
        j["ff"] = yosys["ff"];
        j["bram"] = yosys["bram36"];
        j["dsp"] = yosys["dsp48e1"];
        j["parameters"] = yosys["parameters"];
        j["config"] = yosys["config"];
        j["yosys_version"] = yosys["yosys_version"];
        // The RTL's records and result words have the paper's 10-bit coordinates, which are no
        // parameter of rtl/: another soc.coordinate_bits is another design.
        j["same_design_point"] =
            synthesized == rtl_parameters(block, c) && c.coordinate_bits == kPaperCoordinateBits;
        return j;
    }
    return nullptr;
}

}  // namespace binofeat::model
