// The match executor as RTL in the SoC (`match_executor.implementation=rtl`, docs/rtl.md): the
// verilated rtl/match_executor/ (match_executor_verilated.hpp), one PL clock cycle per
// activation of an SC_METHOD woken by the twins' ClockTick, with a transactor on its sides: the
// frame port and the three read ports from the SoC's MultiBuffer (the sections taken with
// try_frame, read over mb2me as the TLM model reads them, served one record per cycle a cycle
// after the address, as block RAM), the Tx FIFO port (tx_ready = the FIFO has room) and the
// section releases. The RTL drives the SoC: its words are what the DMA sends.
//
// Beside it, the TLM MatchExecutor runs as a shadow (MatchExecutorShadowSides) on the same
// inputs: it sees the multi buffer's frames without taking them, the registers the processor
// programmed here, and a copy of the Tx FIFO that drains when the SoC's does. Both report each
// frame's start, each word and each end-of-frame word with its cycle to a CosimComparison
// (stats.json `cosim.match_executor`).
//
// Within a cycle the wrapper evaluates again whenever the multi buffer or the FIFO changes (a
// section closed, a word taken by the DMA, in a later delta of the same edge): the RTL sees what
// the TLM model sees in that cycle. Its inputs only ever rise within a cycle (a frame becomes
// complete, room appears), so what it did on an earlier evaluation stays done.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <array>
#include <deque>
#include <memory>
#include <systemc>
#include <vector>

#include "common/clock.hpp"
#include "common/clock_tick.hpp"
#include "common/cosim.hpp"
#include "common/registers.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "match_executor/match_executor.hpp"
#include "match_executor/match_executor_interface.hpp"
#include "match_executor/match_executor_verilated.hpp"
#include "match_executor_config.hpp"
#include "multi_buffer/multi_buffer.hpp"
#include "tx_fifo/tx_fifo.hpp"

namespace binofeat::model {

class MatchExecutorRtl : public sc_core::sc_module,
                         public MatchExecutorInterface,
                         private MatchExecutorShadowSides {
  public:
    tlm_utils::simple_initiator_socket<MatchExecutorRtl> mb2me;
    tlm_utils::simple_target_socket<RegisterFile> regs;

    // `model`: the verilated RTL (its parameters are the configuration's); `tx_depth`: the Tx
    // FIFO's.
    MatchExecutorRtl(sc_core::sc_module_name name, const MatchExecutorConfig& cfg, bool binocular,
                     int register_access_cycles, std::unique_ptr<VerilatedMatchExecutor> model,
                     const Clock& pl, const ClockTick& clock, MultiBuffer& mb, TxFifo& tx,
                     int tx_depth, Stats& stats, Tracer& tracer);
    tlm::tlm_initiator_socket<>& mb2me_socket() override { return mb2me; }
    tlm::tlm_target_socket<>& regs_socket() override { return regs; }
    const CosimComparison* cosim() const override { return &comparison_; }
    // The RTL's own signals into `vcd_path` (Verilator's VCD writer) from now on.
    bool trace_rtl(const std::string& vcd_path) override {
        model_->trace(vcd_path);
        return true;
    }

  private:
    void end_of_simulation() override;
    void step();
    void evaluate(std::uint64_t c);
    void take(std::uint64_t c);
    void send(std::uint64_t c);
    void account(std::uint64_t c);  // a finished cycle's figures, from its last evaluation
    void flush_events();

    // The TLM reference's sides.
    MultiBuffer::FrameSections wait_frame(int k) override;
    std::vector<Feature> records(int section) override;
    MatchParams params() override { return match_params(regfile_); }
    void frame_started(int k, std::uint64_t cycle) override;
    void push(const TxWord& w) override;
    void popped();  // the SoC's FIFO gave a word to the DMA: so does the copy

    void unused_b_transport(tlm::tlm_generic_payload& p, sc_core::sc_time&);

    bool binocular_;
    std::unique_ptr<VerilatedMatchExecutor> model_;
    const Clock& pl_;
    const ClockTick& clock_;
    MultiBuffer& mb_;
    TxFifo& tx_;
    int tx_depth_;
    Stats& stats_;
    RegisterFile regfile_;
    Activity& activity_;
    Probe fsm_, frame_, iteration_;

    // The cycle being evaluated, and what has happened in it so far.
    std::uint64_t cycle_ = 0;
    bool evaluated_ = false;
    bool taken_ = false, sent_ = false, released_previous_ = false, released_right_ = false;
    VerilatedMatchInputs in_;
    VerilatedMatchOutputs out_;
    std::vector<CosimEvent> cycle_events_;  // this cycle's, reported when it ends
    std::array<std::vector<Feature>, kSections> section_records_;  // read at each take

    // Frames: the next to take, those taken and not ended (oldest first) with their start.
    int next_frame_ = 0;
    struct OpenFrame {
        int frame;
        std::uint64_t start;
        int iterations = 0;
    };
    std::deque<OpenFrame> open_;
    std::uint32_t previous_state_ = 0;
    bool busy_ = false;
    std::uint64_t busy_since_ = 0, stall_since_ = 0;
    bool stalled_ = false;

    // The TLM reference and its private surroundings.
    Stats reference_stats_;
    Tracer reference_tracer_;
    int mirror_level_ = 0, mirror_debt_ = 0;
    sc_core::sc_event mirror_room_;
    tlm_utils::simple_target_socket<MatchExecutorRtl> reference_mb2me_;    // never used
    tlm_utils::simple_initiator_socket<MatchExecutorRtl> reference_regs_;  // never used
    std::unique_ptr<MatchExecutor> reference_;
    CosimComparison comparison_;
};

}  // namespace binofeat::model
