// What the SoC needs of a match executor, whichever implementation it builds: the
// transaction-level MatchExecutor or its cycle-level twin MatchExecutorCycle (check mode).
// make_match_executor() (match_executor_factory.hpp) chooses one.
#pragma once

#include <string>
#include <tlm>

#include "common/cosim.hpp"

namespace binofeat::model {

class MatchExecutorInterface {
  public:
    virtual ~MatchExecutorInterface() = default;
    // The initiator of the reads from the multi buffer (its mb2me port).
    virtual tlm::tlm_initiator_socket<>& mb2me_socket() = 0;
    // The register file (AXI-Lite): the checks' thresholds.
    virtual tlm::tlm_target_socket<>& regs_socket() = 0;
    // The RTL co-simulation's comparison with the TLM model (nullptr for the C++ models).
    virtual const CosimComparison* cosim() const { return nullptr; }
    // The RTL's own signals into a VCD at `vcd_path` (false for the C++ models: nothing written).
    virtual bool trace_rtl(const std::string& /*vcd_path*/) { return false; }
};

}  // namespace binofeat::model
