#include "match_executor/match_executor.hpp"

#include <algorithm>

#include "io/results.hpp"

namespace binofeat::model {

MatchExecutor::MatchExecutor(sc_core::sc_module_name name, const MatchExecutorConfig& cfg,
                             bool binocular, int coordinate_bits, int register_access_cycles,
                             const Clock& pl, MultiBuffer& mb, TxFifo& tx, Stats& stats,
                             Tracer& tracer, MatchExecutorShadowSides* shadow)
    : sc_module(name),
      mb2me("mb2me"),
      regs("regs"),
      cfg_(cfg),
      binocular_(binocular),
      coordinate_bits_(coordinate_bits),
      pl_(pl),
      mb_(mb),
      tx_(tx),
      stats_(stats),
      regfile_(match_registers(cfg.cores)),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))),
      shadow_(shadow) {
    regs.register_b_transport(&regfile_, &RegisterFile::b_transport);
    regfile_.set_access_time(pl_.at(static_cast<std::uint64_t>(register_access_cycles)));
    fsm_ = tracer.probe(basename(), "fsm_state", 3);
    frame_ = tracer.probe(basename(), "frame", 16);
    iteration_ = tracer.probe(basename(), "iteration", 16);
    SC_HAS_PROCESS(MatchExecutor);
    SC_THREAD(run);
}

std::vector<Register> match_registers(int cores) {
    return {{0x0, "HAMMING_THRESHOLD", Access::RW, 0, "a match passes when distance <= this"},
            {0x4, "PARALLEL_TOLERANCE", Access::RW, 0, "stereo: |yL - yR| <= this"},
            {0x8, "MAX_DISPARITY", Access::RW, 0, "stereo: 0 <= xL - xR <= this"},
            {0xC, "CORES", Access::RO, static_cast<std::uint32_t>(cores),
             "match-core groups (synthesis parameter)"},
            {0x10, "RATIO_PERCENT", Access::RW, 0,
             "ratio test: best x 100 < this x second best (0: off)"},
            {0x14, "LEFT_RIGHT", Access::RW, 0,
             "bit 0: stereo left-right consistency check (a reverse pass first)"}};
}

MatchParams match_params(const RegisterFile& regs) {
    MatchParams p;
    p.hamming_threshold = static_cast<int>(regs.read("HAMMING_THRESHOLD"));
    p.parallel_tolerance = static_cast<int>(regs.read("PARALLEL_TOLERANCE"));
    p.max_disparity = static_cast<int>(regs.read("MAX_DISPARITY"));
    p.ratio_percent = static_cast<int>(regs.read("RATIO_PERCENT"));
    p.left_right = (regs.read("LEFT_RIGHT") & 1) != 0;
    return p;
}

void MatchExecutor::run() {
    const std::string name = basename();
    const int groups = cfg_.cores;
    std::vector<MatchCore> trace(static_cast<std::size_t>(groups)),
        stereo(static_cast<std::size_t>(groups));
    for (int k = 0;; ++k) {
        state(Fsm::Idle);
        const MultiBuffer::FrameSections secs =
            shadow_ ? shadow_->wait_frame(k) : mb_.wait_frame(k);
        frame_.set(static_cast<std::uint64_t>(k));
        const MatchParams mp = shadow_ ? shadow_->params() : match_params(regfile_);
        const std::vector<Feature> rl = read(secs.rl), rr = read(secs.rr), rp = read(secs.rp);
        const bool do_stereo = binocular_;
        const bool do_trace = secs.rp >= 0;
        // The candidate streams laid out for MatchCore::offer_all (the same registers as offering
        // them one by one, computed many candidates at a time).
        const CandidateTable left(rl), right(rr), previous(rp);
        std::uint64_t cycle = pl_.now_edge();
        pl_.wait_until(cycle);
        if (shadow_) shadow_->frame_started(k, cycle);
        const sc_core::sc_time start = sc_core::sc_time_stamp();
        sc_core::sc_time working_since = start;  // busy, apart from Tx FIFO stalls
        const std::size_t candidates =
            std::max(do_stereo ? rr.size() : 0, do_trace ? rp.size() : 0);
        int iteration = 0;
        // The left-right check's reverse pass: every right point against the left ones, on the
        // stereo cores, the trace cores idle; TRANSPORT writes each core's best left index into
        // a table (one cycle per core), which the stereo results are then checked against.
        std::vector<int> reverse;
        const bool lr = do_stereo && mp.left_right;
        if (lr) reverse.assign(rr.size(), -1);
        for (std::size_t r0 = 0; lr && r0 < rr.size(); r0 += static_cast<std::size_t>(groups)) {
            const int g = static_cast<int>(std::min<std::size_t>(groups, rr.size() - r0));
            iteration_.set(static_cast<std::uint64_t>(iteration++));
            state(Fsm::Load);
            for (int j = 0; j < g; ++j) stereo[j].load(rr[r0 + j]);
            cycle += static_cast<std::uint64_t>(g);
            pl_.wait_until(cycle);
            state(Fsm::Running);
            for (int j = 0; j < g; ++j) stereo[j].offer_all(left);
            cycle += rl.size() + static_cast<std::uint64_t>(cfg_.core_latency);
            pl_.wait_until(cycle);
            state(Fsm::Transport);
            for (int j = 0; j < g; ++j) reverse[r0 + j] = stereo[j].best_index();
            cycle += static_cast<std::uint64_t>(g);
            pl_.wait_until(cycle);
            state(Fsm::Clear);
            cycle += static_cast<std::uint64_t>(cfg_.clear_cycles);
            pl_.wait_until(cycle);
        }
        if (lr) {
            activity_.add(working_since, sc_core::sc_time_stamp());
            working_since = sc_core::sc_time_stamp();
        }
        const std::size_t queries = do_trace || do_stereo ? rl.size() : 0;
        for (std::size_t q0 = 0; q0 < queries; q0 += static_cast<std::size_t>(groups)) {
            const int g = static_cast<int>(std::min<std::size_t>(groups, queries - q0));
            iteration_.set(static_cast<std::uint64_t>(iteration++));
            state(Fsm::Load);
            for (int j = 0; j < g; ++j) {
                trace[j].load(rl[q0 + j]);
                stereo[j].load(rl[q0 + j]);
            }
            cycle += static_cast<std::uint64_t>(g);
            pl_.wait_until(cycle);
            state(Fsm::Running);
            // Every core sees its candidates in stream order, one per cycle; the cores are
            // independent, so each runs through its stream in turn.
            for (int j = 0; j < g; ++j) {
                if (do_trace) trace[j].offer_all(previous);
                if (do_stereo) stereo[j].offer_all(right);
            }
            cycle += candidates;
            cycle += static_cast<std::uint64_t>(cfg_.core_latency);
            pl_.wait_until(cycle);
            state(Fsm::Transport);
            for (int j = 0; j < g; ++j) {
                const int query = static_cast<int>(q0) + j;
                for (int kind = 0; kind < 2; ++kind) {
                    const bool enabled = kind == 0 ? do_trace : do_stereo;
                    if (!enabled) continue;
                    Match m;
                    const bool pass =
                        kind == 0
                            ? core_result(trace[j], MatchKind::Trace, k, query, mp, m)
                            : core_result(stereo[j], MatchKind::Stereo, k, query, mp, m, &reverse);
                    if (pass) {
                        const sc_core::sc_time before = sc_core::sc_time_stamp();
                        push({pack_result(m, coordinate_bits_), k,
                              false});  // may stall on a full FIFO
                        if (sc_core::sc_time_stamp() > before) {
                            activity_.add(working_since, before);
                            stats_.stall(name, "tx_fifo", sc_core::sc_time_stamp() - before);
                            working_since = sc_core::sc_time_stamp();
                        }
                        cycle = std::max(cycle, pl_.now_edge());
                    }
                    pl_.wait_until(++cycle);
                }
            }
            state(Fsm::Clear);
            cycle += static_cast<std::uint64_t>(cfg_.clear_cycles);
            pl_.wait_until(cycle);
            activity_.add(working_since, sc_core::sc_time_stamp());
            working_since = sc_core::sc_time_stamp();
        }
        push({0, k, true});
        state(Fsm::Idle);
        stats_.stage(name, k, start, sc_core::sc_time_stamp());
        stats_.frame_value(k, "match_iterations", static_cast<std::uint64_t>(iteration));
        if (secs.rp >= 0 && !shadow_) mb_.release(secs.rp);
        if (secs.rr >= 0 && !shadow_) mb_.release(secs.rr);
        // The current left stays: it is the next frame's RP.
    }
}

}  // namespace binofeat::model
