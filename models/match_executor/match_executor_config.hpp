// The configuration of the match executor: match-core groups and the FSM state lengths
// (docs/parameters.md).
#pragma once

#include "common/registration.hpp"

namespace binofeat::model {

struct MatchExecutorConfig {
    int cores = 8;         // match-core groups (one T and one S core each)
    int core_latency = 2;  // XOR/popcount tree + compare, after the last candidate
    int clear_cycles = 1;
};

// Binds the fields to the `match_executor.*` parameters.
void register_params(ParamTable& t, MatchExecutorConfig& c);
// Describes the block's own figures of stats.json (match_executor_figures.cpp).
void register_figures(FigureRegistry& registry, const MatchExecutorConfig& c);

}  // namespace binofeat::model
