// The match executor the SoC builds: MatchExecutor, or with `twin_clock` (the check mode) its
// cycle-level twin MatchExecutorCycle stepped by that clock.
#pragma once

#include <memory>
#include <systemc>

#include "common/clock.hpp"
#include "common/clock_tick.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "match_executor/match_executor_interface.hpp"
#include "match_executor_config.hpp"
#include "multi_buffer/multi_buffer.hpp"
#include "tx_fifo/tx_fifo.hpp"

namespace binofeat::model {

// The parameters are MatchExecutorCycle's; `injected_cycles` (soc.check_inject_cycles, a
// test-only fault) is the twin's alone.
std::unique_ptr<MatchExecutorInterface> make_match_executor(
    sc_core::sc_module_name name, const MatchExecutorConfig& cfg, bool binocular,
    int register_access_cycles, int injected_cycles, const Clock& pl, const ClockTick* twin_clock,
    MultiBuffer& mb, TxFifo& tx, Stats& stats, Tracer& tracer);

}  // namespace binofeat::model
