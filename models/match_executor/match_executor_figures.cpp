// The match executor's own figures in stats.json (models/common/figures.hpp).
#include "common/figures.hpp"
#include "match_executor_config.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const MatchExecutorConfig&) {
    registry.add("frames[].match_iterations", "iterations",
                 "iterations of the match FSM (LOAD..CLEAR) the frame took", "match_executor");
    registry.add("stages.match_executor.stalled_cycles.tx_fifo", "cycles",
                 "TRANSPORT waited for room in the full Tx FIFO", "match_executor");
}

}  // namespace binofeat::model
