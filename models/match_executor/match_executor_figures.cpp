// The match executor's own figures in stats.json (models/common/figures.hpp).
#include "common/figures.hpp"
#include "match_executor_config.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const MatchExecutorConfig&) {
    registry.add("frames[].match_iterations", "iterations",
                 "iterations of the match FSM (LOAD..CLEAR) the frame took", "match_executor");
    registry.add("stages.match_executor.stalled_cycles.tx_fifo", "cycles",
                 "TRANSPORT waited for room in the full Tx FIFO", "match_executor");
    // The RTL co-simulation (match_executor.implementation=rtl, docs/rtl.md).
    registry.add("cosim.match_executor.frames_compared", "frames",
                 "frames whose end-of-frame words the RTL and the TLM model both sent",
                 "match_executor");
    registry.add("cosim.match_executor.events_compared", "events",
                 "frame starts, result words and end-of-frame words paired between RTL and TLM",
                 "match_executor");
    registry.add("cosim.match_executor.max_cycle_difference", "cycles",
                 "largest difference between the cycle of an RTL event and the TLM model's",
                 "match_executor");
    registry.add("cosim.match_executor.first_difference", "",
                 "the first paired event that differs in cycle, kind or value (null: none)",
                 "match_executor");
    registry.add("cosim.match_executor.unmatched_events", "events",
                 "events one side reported and the other did not, before the run's last cycle",
                 "match_executor");
}

}  // namespace binofeat::model
