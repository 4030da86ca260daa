#include "match_executor/match_executor_factory.hpp"

#include <stdexcept>

#include "match_executor/match_executor.hpp"
#include "match_executor/match_executor_cycle.hpp"
#include "match_executor/match_executor_rtl.hpp"
#include "match_executor/match_executor_verilated.hpp"

namespace binofeat::model {

std::unique_ptr<MatchExecutorInterface> make_match_executor(sc_core::sc_module_name name,
                                                            const MatchExecutorConfig& cfg,
                                                            const MatchExecutorSurroundings& s,
                                                            const Clock& pl, MultiBuffer& mb,
                                                            TxFifo& tx, Stats& stats,
                                                            Tracer& tracer) {
    if (cfg.implementation == "rtl") {
        VerilatedMatchParameters p{cfg.cores, cfg.core_latency, cfg.clear_cycles, s.section_records,
                                   cfg.rtl_injected_stage};
        p.coordinate_bits = s.coordinate_bits;
        std::unique_ptr<VerilatedMatchExecutor> model = make_verilated_match_executor(p);
        // The configuration's check (validate) refused a missing model already.
        if (!model || s.rtl_clock == nullptr) throw std::logic_error(verilated_match_problem(p));
        return std::make_unique<MatchExecutorRtl>(name, cfg, s.binocular, s.register_access_cycles,
                                                  std::move(model), pl, *s.rtl_clock, mb, tx,
                                                  s.tx_depth, stats, tracer);
    }
    if (s.twin_clock == nullptr) {
        return std::make_unique<MatchExecutor>(name, cfg, s.binocular, s.coordinate_bits,
                                               s.register_access_cycles, pl, mb, tx, stats, tracer);
    }
    return std::make_unique<MatchExecutorCycle>(name, cfg, s.binocular, s.coordinate_bits,
                                                s.register_access_cycles, s.injected_cycles, pl,
                                                *s.twin_clock, mb, tx, stats, tracer);
}

}  // namespace binofeat::model
