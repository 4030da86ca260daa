// The match executor the SoC builds: MatchExecutor, or with `twin_clock` (the check mode) its
// cycle-level twin MatchExecutorCycle stepped by that clock, or with
// `match_executor.implementation=rtl` the verilated RTL (MatchExecutorRtl) stepped by
// `rtl_clock`, the C++ model beside it as its reference.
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
// test-only fault) is the twin's alone; `section_records` (algo.max_records) and `tx_depth`
// (tx_fifo.depth) are the RTL's.
struct MatchExecutorSurroundings {
    bool binocular = true;
    int coordinate_bits = kPaperCoordinateBits;
    int register_access_cycles = 0, injected_cycles = 0, section_records = 0, tx_depth = 0;
    const ClockTick* twin_clock = nullptr;
    const ClockTick* rtl_clock = nullptr;
};
std::unique_ptr<MatchExecutorInterface> make_match_executor(sc_core::sc_module_name name,
                                                            const MatchExecutorConfig& cfg,
                                                            const MatchExecutorSurroundings& s,
                                                            const Clock& pl, MultiBuffer& mb,
                                                            TxFifo& tx, Stats& stats,
                                                            Tracer& tracer);

}  // namespace binofeat::model
