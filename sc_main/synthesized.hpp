// Yosys's figures of the RTL blocks (synth/<block>.json, written by scripts/synth.sh and embedded
// at build time), for stats.json beside the resource model's estimate (docs/resources.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "soc_config.hpp"

namespace binofeat::model {

// The RTL blocks synth/ has figures of (rtl/<block>/).
std::vector<std::string> synthesized_blocks();

// resources.synthesized.<block>: Yosys's LUT as logic, LUT as memory, FF, RAMB36 equivalents and
// DSP48E1 in the model's columns (lut, lutram, ff, bram, dsp), the parameters and configuration it
// synthesized, its version, and `same_design_point`: whether this run's configuration gives the
// block those parameters (when it does not, the figures are another design point's:
// scripts/synth.sh CONFIG makes this one's). Null for a block without RTL.
nlohmann::ordered_json synthesized_figures(const std::string& block, const SocConfig& c);

}  // namespace binofeat::model
