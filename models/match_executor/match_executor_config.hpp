// The configuration of the match executor: match-core groups and the FSM state lengths
// (docs/parameters.md).
#pragma once

#include <string>

#include "common/registration.hpp"

namespace binofeat::model {

struct MatchExecutorConfig {
    int cores = 8;         // match-core groups (one T and one S core each)
    int core_latency = 2;  // XOR/popcount tree + compare, after the last candidate
    int clear_cycles = 1;
    // "tlm": the C++ model; "rtl": the verilated rtl/match_executor/ drives the SoC, the C++ model
    // runs beside it and the two are compared cycle by cycle (docs/rtl.md).
    std::string implementation = "tlm";
    bool rtl_injected_stage = false;  // test only: the RTL with one more distance register
};

// Binds the fields to the `match_executor.*` parameters.
void register_params(ParamTable& t, MatchExecutorConfig& c);
// Describes the block's own figures of stats.json (match_executor_figures.cpp).
void register_figures(FigureRegistry& registry, const MatchExecutorConfig& c);

}  // namespace binofeat::model
