// The configuration of the match executor: match-core groups and the FSM state lengths
// (docs/parameters.md).
#pragma once

namespace binofeat {
class ParamTable;
}

namespace binofeat::model {

struct MatchExecutorConfig {
    int cores = 8;         // match-core groups (one T and one S core each)
    int core_latency = 2;  // XOR/popcount tree + compare, after the last candidate
    int clear_cycles = 1;
};

// Binds the fields to the `match_executor.*` parameters.
void register_params(ParamTable& t, MatchExecutorConfig& c);

}  // namespace binofeat::model
