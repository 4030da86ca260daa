#include "match_executor_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, MatchExecutorConfig& c) {
    t.add("match_executor.cores", &c.cores, 1, 4096, "groups",
          "match-core groups (a trace and a stereo core each)");
    t.add("match_executor.core_latency", &c.core_latency, 0, 100, "cycles",
          "match core latency after the last candidate");
    t.add("match_executor.clear_cycles", &c.clear_cycles, 0, 100, "cycles", "CLEAR state length");
    t.add("match_executor.implementation", &c.implementation, {"tlm", "rtl"},
          "tlm: the C++ model; rtl: the verilated RTL in the SoC, compared with the C++ model "
          "cycle by cycle (stats.json cosim)");
    t.add("match_executor.rtl_injected_stage", &c.rtl_injected_stage,
          "test only: with implementation=rtl, the RTL verilated with one more distance register "
          "(the comparison must catch it)");
}

}  // namespace binofeat::model
