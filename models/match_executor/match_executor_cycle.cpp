#include "match_executor/match_executor_cycle.hpp"

#include <algorithm>

#include "io/results.hpp"

namespace binofeat::model {

MatchExecutorCycle::MatchExecutorCycle(sc_core::sc_module_name name, const MatchExecutorConfig& cfg,
                                       bool binocular, int coordinate_bits,
                                       int register_access_cycles, int injected_cycles,
                                       const Clock& pl, const ClockTick& clock, MultiBuffer& mb,
                                       TxFifo& tx, Stats& stats, Tracer& tracer)
    : sc_module(name),
      mb2me("mb2me"),
      regs("regs"),
      cfg_(cfg),
      binocular_(binocular),
      coordinate_bits_(coordinate_bits),
      injected_cycles_(injected_cycles),
      pl_(pl),
      clock_(clock),
      mb_(mb),
      tx_(tx),
      stats_(stats),
      regfile_(match_registers(cfg.cores)),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))),
      trace_(static_cast<std::size_t>(cfg.cores)),
      stereo_(static_cast<std::size_t>(cfg.cores)) {
    regs.register_b_transport(&regfile_, &RegisterFile::b_transport);
    regfile_.set_access_time(pl_.at(static_cast<std::uint64_t>(register_access_cycles)));
    fsm_ = tracer.probe(basename(), "fsm_state", 3);
    frame_ = tracer.probe(basename(), "frame", 16);
    iteration_ = tracer.probe(basename(), "iteration", 16);
    SC_HAS_PROCESS(MatchExecutorCycle);
    SC_METHOD(step);
    sensitive << clock_.posedge_event();
    dont_initialize();
}

void MatchExecutorCycle::set_state(State s, std::uint64_t cycle) {
    state_ = s;
    count_ = 0;
    // The VCD shows the FSM's encoding (Idle 0, Load 1, Running 2, Transport 3, Clear 4).
    const std::uint64_t code = s == State::Eof ? 0 : static_cast<std::uint64_t>(s);
    fsm_.set(code, pl_.at(cycle));
}

// Idle: frame k starts in the cycle its images are complete (or the cycle after the previous
// frame, if they already are).
bool MatchExecutorCycle::begin_frame(std::uint64_t c) {
    if (!mb_.try_frame(frame_index_, secs_)) return false;
    const int k = frame_index_;
    frame_.set(static_cast<std::uint64_t>(k), pl_.at(c));
    params_ = match_params(regfile_);
    rl_ = read_section(mb2me, mb_, secs_.rl);
    rr_ = read_section(mb2me, mb_, secs_.rr);
    rp_ = read_section(mb2me, mb_, secs_.rp);
    do_stereo_ = binocular_;
    do_trace_ = secs_.rp >= 0;
    forward_candidates_ = std::max(do_stereo_ ? rr_.size() : 0, do_trace_ ? rp_.size() : 0);
    forward_queries_ = do_trace_ || do_stereo_ ? rl_.size() : 0;
    iterations_ = 0;
    start_ = c;
    cursor_ = c;
    working_since_ = pl_.at(c);
    // The left-right check: first the reverse pass, the right points against the left ones.
    reverse_ = do_stereo_ && params_.left_right && !rr_.empty();
    if (do_stereo_ && params_.left_right) reverse_table_.assign(rr_.size(), -1);
    if (reverse_) {
        queries_ = rr_.size();
        candidates_ = rl_.size();
        q0_ = 0;
        begin_iteration();
    } else {
        begin_forward();
    }
    return true;
}

void MatchExecutorCycle::begin_forward() {
    reverse_ = false;
    queries_ = forward_queries_;
    candidates_ = forward_candidates_;
    q0_ = 0;
    if (queries_ == 0) {
        set_state(State::Eof, cursor_);
    } else {
        begin_iteration();
    }
}

void MatchExecutorCycle::begin_iteration() {
    g_ = static_cast<int>(
        std::min<std::size_t>(static_cast<std::size_t>(cfg_.cores), queries_ - q0_));
    iteration_.set(static_cast<std::uint64_t>(iterations_++), pl_.at(cursor_));
    set_state(State::Load, cursor_);
}

// One activation per clock edge (and, while waiting, per event): performs every action due in
// the current cycle, then sleeps until the next action's cycle or the event it waits for.
void MatchExecutorCycle::step() {
    const std::uint64_t c = pl_.now_edge();
    const std::string name = basename();
    while (true) {
        if (state_ != State::Idle && !stalled_ && cursor_ > c) {
            next_trigger();  // the clock: the next cycle
            return;
        }
        switch (state_) {
            case State::Idle:
                if (!begin_frame(c)) {
                    next_trigger(mb_.changed_event());
                    return;
                }
                break;
            case State::Load: {  // record q0 + count into core group `count`
                const auto j = static_cast<std::size_t>(count_);
                if (reverse_) {
                    stereo_[j].load(rr_[q0_ + j]);
                } else {
                    trace_[j].load(rl_[q0_ + j]);
                    stereo_[j].load(rl_[q0_ + j]);
                }
                ++cursor_;
                if (++count_ == static_cast<std::uint64_t>(g_)) set_state(State::Running, cursor_);
                break;
            }
            case State::Running: {  // candidate `count` to every core, then the core latency
                const std::size_t i = count_;
                if (reverse_ && i < candidates_) {
                    for (int j = 0; j < g_; ++j) stereo_[static_cast<std::size_t>(j)].offer(rl_[i]);
                } else if (i < candidates_) {
                    for (int j = 0; j < g_; ++j) {
                        if (do_trace_ && i < rp_.size())
                            trace_[static_cast<std::size_t>(j)].offer(rp_[i]);
                        if (do_stereo_ && i < rr_.size())
                            stereo_[static_cast<std::size_t>(j)].offer(rr_[i]);
                    }
                }
                ++cursor_;
                ++count_;
                if (count_ >= candidates_ + static_cast<std::uint64_t>(cfg_.core_latency))
                    set_state(State::Transport, cursor_);
                if (candidates_ + static_cast<std::uint64_t>(cfg_.core_latency) == 0) --cursor_;
                break;
            }
            case State::Transport: {  // slot `count`: core group count / 2, trace then stereo
                if (reverse_) {       // one cycle per core: its best left point into the table
                    if (static_cast<int>(count_) >= g_) {
                        set_state(State::Clear, cursor_);
                        break;
                    }
                    const auto j = static_cast<std::size_t>(count_);
                    reverse_table_[q0_ + j] = stereo_[j].best_index();
                    ++cursor_;
                    ++count_;
                    break;
                }
                const int slots = 2 * g_;
                if (static_cast<int>(count_) >= slots) {
                    set_state(State::Clear, cursor_);
                    break;
                }
                const int j = static_cast<int>(count_) / 2;
                const int kind = static_cast<int>(count_) % 2;
                const bool enabled = kind == 0 ? do_trace_ : do_stereo_;
                if (!enabled) {
                    ++count_;
                    break;
                }
                const int query = static_cast<int>(q0_) + j;
                Match m;
                const bool pass =
                    kind == 0 ? core_result(trace_[static_cast<std::size_t>(j)], MatchKind::Trace,
                                            frame_index_, query, params_, m)
                              : core_result(stereo_[static_cast<std::size_t>(j)], MatchKind::Stereo,
                                            frame_index_, query, params_, m, &reverse_table_);
                if (pass) {
                    if (!tx_.try_push({pack_result(m, coordinate_bits_), frame_index_, false})) {
                        if (!stalled_) {
                            stalled_ = true;
                            stalled_since_ = pl_.at(c);
                        }
                        next_trigger(tx_.data_read_event());
                        return;
                    }
                    if (stalled_) {
                        activity_.add(working_since_, stalled_since_);
                        stats_.stall(name, "tx_fifo", sc_core::sc_time_stamp() - stalled_since_);
                        working_since_ = sc_core::sc_time_stamp();
                        stalled_ = false;
                    }
                }
                cursor_ = std::max(cursor_, c) + 1;
                ++count_;
                break;
            }
            case State::Clear: {
                const std::uint64_t last =
                    !reverse_ && queries_ - q0_ <= static_cast<std::size_t>(cfg_.cores)
                        ? static_cast<std::uint64_t>(injected_cycles_)
                        : 0;
                if (count_ < static_cast<std::uint64_t>(cfg_.clear_cycles) + last) {
                    ++cursor_;
                    ++count_;
                    break;
                }
                activity_.add(working_since_, pl_.at(cursor_));
                working_since_ = pl_.at(cursor_);
                q0_ += static_cast<std::size_t>(g_);
                if (q0_ < queries_) {
                    begin_iteration();
                } else if (reverse_) {
                    begin_forward();
                } else {
                    set_state(State::Eof, cursor_);
                }
                break;
            }
            case State::Eof:
                if (!tx_.try_push({0, frame_index_, true})) {
                    stalled_ = true;
                    next_trigger(tx_.data_read_event());
                    return;
                }
                stalled_ = false;
                fsm_.set(0);
                stats_.stage(name, frame_index_, pl_.at(start_), sc_core::sc_time_stamp());
                stats_.frame_value(frame_index_, "match_iterations",
                                   static_cast<std::uint64_t>(iterations_));
                if (secs_.rp >= 0) mb_.release(secs_.rp);
                if (secs_.rr >= 0) mb_.release(secs_.rr);
                ++frame_index_;
                state_ = State::Idle;
                break;
        }
    }
}

}  // namespace binofeat::model
