// The Match Executor (Figures 6-8): N match-core groups, each a trace core (current left vs
// previous left) and a stereo core (current left vs current right), driven by the FSM
// LOAD -> RUNNING -> TRANSPORT -> CLEAR. Cycle contract per iteration of g <= N queries:
//   LOAD g (one record per cycle from RL); RUNNING max(|RR|, |RP|) + core_latency (candidates
//   one per cycle to all cores at once); TRANSPORT one cycle per enabled core, a passing result
//   enters the Tx FIFO (stalls while it is full); CLEAR clear_cycles.
// The cores are binofeat::MatchCore, so the results are the reference's.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <systemc>
#include <tlm>

#include "algorithm/match.hpp"
#include "common/clock.hpp"
#include "common/registers.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "match_executor/match_executor_interface.hpp"
#include "match_executor_config.hpp"
#include "multi_buffer/multi_buffer.hpp"
#include "tx_fifo/tx_fifo.hpp"

namespace binofeat::model {

// The register file (AXI-Lite), and the thresholds as the processor programmed them (read at
// the start of each frame).
std::vector<Register> match_registers(int cores);
MatchParams match_params(const RegisterFile& regs);

// What a MatchExecutor run as a shadow sees instead of the blocks beside it: the RTL
// co-simulation's TLM reference (match_executor_rtl.hpp) observes the multi buffer without taking
// or releasing sections, reads the registers the processor programmed into the RTL's register
// file, and pushes into its own copy of the Tx FIFO, which drains with the SoC's.
class MatchExecutorShadowSides {
  public:
    virtual ~MatchExecutorShadowSides() = default;
    virtual MultiBuffer::FrameSections wait_frame(int k) = 0;  // blocks until frame k is complete
    virtual std::vector<Feature> records(int section) = 0;
    virtual MatchParams params() = 0;
    virtual void frame_started(int k, std::uint64_t cycle) = 0;
    virtual void push(const TxWord& w) = 0;  // blocks while the copy is full
};

class MatchExecutor : public sc_core::sc_module, public MatchExecutorInterface {
  public:
    enum class Fsm { Idle, Load, Running, Transport, Clear };
    tlm_utils::simple_initiator_socket<MatchExecutor> mb2me;
    tlm_utils::simple_target_socket<RegisterFile> regs;  // AXI-Lite: the checks' thresholds

    // `binocular`: whether there is a right image to match against (the stereo pass);
    // `coordinate_bits`: the records' x and y and the result word's (soc.coordinate_bits);
    // `register_access_cycles`: the processor's AXI-Lite access time (arm.reg_access_cycles).
    // `shadow`: run as a shadow (above); its mb2me must still be bound, and `mb` and `tx` are not
    // acted on.
    MatchExecutor(sc_core::sc_module_name name, const MatchExecutorConfig& cfg, bool binocular,
                  int coordinate_bits, int register_access_cycles, const Clock& pl, MultiBuffer& mb,
                  TxFifo& tx, Stats& stats, Tracer& tracer,
                  MatchExecutorShadowSides* shadow = nullptr);
    tlm::tlm_initiator_socket<>& mb2me_socket() override { return mb2me; }
    tlm::tlm_target_socket<>& regs_socket() override { return regs; }

  private:
    void run();
    void state(Fsm s) { fsm_.set(static_cast<std::uint64_t>(s)); }
    std::vector<Feature> read(int section) {
        return shadow_ ? shadow_->records(section) : read_section(mb2me, mb_, section);
    }
    void push(const TxWord& w) { shadow_ ? shadow_->push(w) : tx_.push(w); }

    MatchExecutorConfig cfg_;
    bool binocular_;
    int coordinate_bits_;
    const Clock& pl_;
    MultiBuffer& mb_;
    TxFifo& tx_;
    Stats& stats_;
    RegisterFile regfile_;
    Activity& activity_;
    Probe fsm_, frame_, iteration_;
    MatchExecutorShadowSides* shadow_;
};

}  // namespace binofeat::model
