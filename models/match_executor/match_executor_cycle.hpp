// The match executor's cycle-level twin (check mode): the FSM of Figures 6-8 as one SC_METHOD
// stepped by the PL clock, one state per cycle: LOAD takes one RL record per cycle into the
// cores, RUNNING feeds one candidate per cycle to every core at once (RP to the trace cores,
// RR to the stereo cores), the core latency passes, TRANSPORT takes one cycle per enabled core
// and writes a passing result into the Tx FIFO (stalls while it is full), CLEAR clears. The
// method sleeps while the FSM waits for a frame or for FIFO space, and wakes on the multi
// buffer's or the FIFO's event in the cycle it happens.
//
// It shares the golden MatchCore and the blocks around it with the default mode, not the
// default mode's timing code (MatchExecutor::run adds up the same contract as cycle counts).
// `soc.check_inject_cycles` adds cycles to every frame's last CLEAR: a test-only fault that
// the comparison of the two modes must catch.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <systemc>
#include <vector>

#include "algorithm/match.hpp"
#include "common/clock.hpp"
#include "common/clock_tick.hpp"
#include "common/registers.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "match_executor/match_executor.hpp"
#include "match_executor/match_executor_interface.hpp"
#include "match_executor_config.hpp"
#include "multi_buffer/multi_buffer.hpp"

namespace binofeat::model {

class MatchExecutorCycle : public sc_core::sc_module, public MatchExecutorInterface {
  public:
    tlm_utils::simple_initiator_socket<MatchExecutorCycle> mb2me;
    tlm_utils::simple_target_socket<RegisterFile> regs;

    // The parameters are MatchExecutor's, and `injected_cycles` (soc.check_inject_cycles).
    MatchExecutorCycle(sc_core::sc_module_name name, const MatchExecutorConfig& cfg, bool binocular,
                       int coordinate_bits, int register_access_cycles, int injected_cycles,
                       const Clock& pl, const ClockTick& clock, MultiBuffer& mb, TxFifo& tx,
                       Stats& stats, Tracer& tracer);
    tlm::tlm_initiator_socket<>& mb2me_socket() override { return mb2me; }
    tlm::tlm_target_socket<>& regs_socket() override { return regs; }

  private:
    enum class State { Idle, Load, Running, Transport, Clear, Eof };
    void step();
    bool begin_frame(std::uint64_t c);
    void begin_iteration();
    void begin_forward();
    void set_state(State s, std::uint64_t cycle);

    MatchExecutorConfig cfg_;
    bool binocular_;
    int coordinate_bits_;
    int injected_cycles_;  // test only: soc.check_inject_cycles
    const Clock& pl_;
    const ClockTick& clock_;
    MultiBuffer& mb_;
    TxFifo& tx_;
    Stats& stats_;
    RegisterFile regfile_;
    Activity& activity_;
    Probe fsm_, frame_, iteration_;

    State state_ = State::Idle;
    int frame_index_ = 0;
    MultiBuffer::FrameSections secs_;
    MatchParams params_;
    std::vector<Feature> rl_, rr_, rp_;
    std::vector<MatchCore> trace_, stereo_;
    bool do_trace_ = false, do_stereo_ = false;
    bool reverse_ = false;            // in the left-right check's reverse pass
    std::vector<int> reverse_table_;  // right point -> its best left point
    std::size_t forward_queries_ = 0, forward_candidates_ = 0;
    std::size_t queries_ = 0, candidates_ = 0, q0_ = 0;
    int g_ = 0;                 // queries of this iteration
    std::uint64_t cursor_ = 0;  // the cycle of the FSM's next action
    std::uint64_t count_ = 0;   // cycles (or records, candidates, slots) done in this state
    std::uint64_t start_ = 0;   // the frame's first cycle
    int iterations_ = 0;
    bool stalled_ = false;
    sc_core::sc_time stalled_since_, working_since_;
};

}  // namespace binofeat::model
