#include "match_executor/match_executor_factory.hpp"

#include "match_executor/match_executor.hpp"
#include "match_executor/match_executor_cycle.hpp"

namespace binofeat::model {

std::unique_ptr<MatchExecutorInterface> make_match_executor(
    sc_core::sc_module_name name, const MatchExecutorConfig& cfg, bool binocular,
    int register_access_cycles, int injected_cycles, const Clock& pl, const ClockTick* twin_clock,
    MultiBuffer& mb, TxFifo& tx, Stats& stats, Tracer& tracer) {
    if (twin_clock == nullptr) {
        return std::make_unique<MatchExecutor>(name, cfg, binocular, register_access_cycles, pl, mb,
                                               tx, stats, tracer);
    }
    return std::make_unique<MatchExecutorCycle>(name, cfg, binocular, register_access_cycles,
                                                injected_cycles, pl, *twin_clock, mb, tx, stats,
                                                tracer);
}

}  // namespace binofeat::model
