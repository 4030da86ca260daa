// The match executor's FPGA resources (plain C++, no SystemC; docs/resources.md).
#pragma once

#include "algorithm/feature.hpp"
#include "common/resources.hpp"
#include "match_executor/match_executor_config.hpp"

namespace binofeat::model {

// Row "match_executor": `cfg.cores` groups of a trace core (and a stereo core when
// `binocular`) with the stereo checks, the transport mux into the Tx word, the FSM and its
// counters of `section_records` records (algo.max_records), and the checks `match` (algo.*)
// turns on: the ratio test in every core, the left-right table. The records' x and y, the
// result word's and the stereo checks' have `coordinate_bits` (soc.coordinate_bits).
BlockCost match_executor_resources(const MatchExecutorConfig& cfg, bool binocular,
                                   int coordinate_bits, int section_records,
                                   const MatchParams& match);

}  // namespace binofeat::model
