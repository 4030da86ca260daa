#include "match_executor/match_executor_rtl.hpp"

namespace binofeat::model {

namespace {

constexpr std::uint32_t kIdle = 0, kLoad = 1, kTransport = 3, kClear = 4;

std::uint64_t picoseconds(const sc_core::sc_time& t) {
    return static_cast<std::uint64_t>(t.to_seconds() * 1e12 + 0.5);
}

}  // namespace

MatchExecutorRtl::MatchExecutorRtl(sc_core::sc_module_name name, const MatchExecutorConfig& cfg,
                                   bool binocular, int register_access_cycles,
                                   std::unique_ptr<VerilatedMatchExecutor> model, const Clock& pl,
                                   const ClockTick& clock, MultiBuffer& mb, TxFifo& tx,
                                   int tx_depth, Stats& stats, Tracer& tracer)
    : sc_module(name),
      mb2me("mb2me"),
      regs("regs"),
      binocular_(binocular),
      model_(std::move(model)),
      pl_(pl),
      clock_(clock),
      mb_(mb),
      tx_(tx),
      tx_depth_(tx_depth),
      stats_(stats),
      regfile_(match_registers(cfg.cores)),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))),
      reference_stats_(pl.period()),
      reference_mb2me_("reference_mb2me"),
      reference_regs_("reference_regs") {
    regs.register_b_transport(&regfile_, &RegisterFile::b_transport);
    regfile_.set_access_time(pl_.at(static_cast<std::uint64_t>(register_access_cycles)));
    fsm_ = tracer.probe(basename(), "fsm_state", 3);
    frame_ = tracer.probe(basename(), "frame", 16);
    iteration_ = tracer.probe(basename(), "iteration", 16);
    MatchExecutorShadowSides* sides = this;
    // The RTL's result words have the paper's coordinates (the configuration refuses others).
    reference_ = std::make_unique<MatchExecutor>(
        "tlm_reference", cfg, binocular, kPaperCoordinateBits, register_access_cycles, pl, mb, tx,
        reference_stats_, reference_tracer_, sides);
    reference_->mb2me.bind(reference_mb2me_);
    reference_regs_.bind(reference_->regs);
    reference_mb2me_.register_b_transport(this, &MatchExecutorRtl::unused_b_transport);
    tx_.on_pop([this] { popped(); });
    SC_HAS_PROCESS(MatchExecutorRtl);
    SC_METHOD(step);
    sensitive << clock_.posedge_event();
    dont_initialize();
}

// At a clock edge: the previous cycle's edge for the RTL, then this cycle's first evaluation;
// woken again in the same cycle by the multi buffer or the FIFO, another evaluation.
void MatchExecutorRtl::step() {
    const std::uint64_t c = pl_.now_edge();
    if (pl_.at(c) != sc_core::sc_time_stamp()) {  // between edges (the processor's domain)
        next_trigger(clock_.posedge_event());
        return;
    }
    if (!evaluated_ || c != cycle_) {
        if (evaluated_) {
            account(cycle_);
            flush_events();
            model_->dump(picoseconds(pl_.at(cycle_)));
            model_->edge();
        }
        // Block RAM: what a read port addressed in the finished cycle is on its output now.
        auto serve = [this](const VerilatedMatchOutputs::Read& r,
                            std::array<std::uint32_t, 5>& data) {
            if (!r.enable) return;  // the output register keeps its value
            const std::vector<Feature>& section = section_records_[r.section % kSections];
            data = r.index < section.size() ? rtl_record_words(section[r.index])
                                            : std::array<std::uint32_t, 5>{};
        };
        serve(out_.rl, in_.rl_record);
        serve(out_.rr, in_.rr_record);
        serve(out_.rp, in_.rp_record);
        cycle_ = c;
        evaluated_ = true;
        taken_ = sent_ = released_previous_ = released_right_ = false;
    }
    evaluate(c);
    next_trigger(clock_.posedge_event() | mb_.changed_event() | tx_.data_read_event());
}

void MatchExecutorRtl::evaluate(std::uint64_t c) {
    if (!taken_) {  // the frame port: the next frame, once its images are complete
        MultiBuffer::FrameSections f;
        const bool complete = mb_.frame_complete(next_frame_, f);
        auto count = [this](int s) {
            return s < 0 ? 0u : static_cast<std::uint32_t>(mb_.records(s).size());
        };
        in_.frame_valid = complete;
        in_.frame_left_section = complete ? static_cast<std::uint32_t>(f.rl) : 0;
        in_.frame_right_section = complete && f.rr >= 0 ? static_cast<std::uint32_t>(f.rr) : 0;
        in_.frame_previous_section = complete && f.rp >= 0 ? static_cast<std::uint32_t>(f.rp) : 0;
        in_.frame_has_previous = complete && f.rp >= 0;
        in_.frame_left_count = complete ? count(f.rl) : 0;
        in_.frame_right_count = complete ? count(f.rr) : 0;
        in_.frame_previous_count = complete ? count(f.rp) : 0;
    }
    const MatchParams p = match_params(regfile_);
    in_.binocular = binocular_;
    in_.hamming_threshold = static_cast<std::uint32_t>(p.hamming_threshold);
    in_.parallel_tolerance = static_cast<std::uint32_t>(p.parallel_tolerance);
    in_.max_disparity = static_cast<std::uint32_t>(p.max_disparity);
    in_.ratio_percent = static_cast<std::uint32_t>(p.ratio_percent);
    in_.left_right = p.left_right ? 1u : 0u;
    if (!sent_) in_.tx_ready = tx_.num_free() > 0;
    out_ = model_->settle(in_);
    // A frame taken in this cycle opens before a word is sent: an end-of-frame word belongs to
    // the oldest open frame, the taken one only if no other is open.
    if (out_.frame_take && !taken_) take(c);
    if (out_.tx_valid && in_.tx_ready && !sent_) send(c);
    if (out_.release_previous && !released_previous_) {
        released_previous_ = true;
        mb_.release(static_cast<int>(out_.release_previous_section));
    }
    if (out_.release_right && !released_right_) {
        released_right_ = true;
        mb_.release(static_cast<int>(out_.release_right_section));
    }
}

void MatchExecutorRtl::take(std::uint64_t c) {
    taken_ = true;
    MultiBuffer::FrameSections f;
    if (!mb_.try_frame(next_frame_, f)) {
        SC_REPORT_ERROR(name(), "the RTL took a frame whose images are not complete");
        return;
    }
    for (const int s : {f.rl, f.rr, f.rp})
        if (s >= 0) section_records_[static_cast<std::size_t>(s)] = read_section(mb2me, mb_, s);
    frame_.set(static_cast<std::uint64_t>(next_frame_), pl_.at(c));
    open_.push_back({next_frame_, c});
    cycle_events_.push_back({next_frame_, CosimEvent::Kind::Start, 0, c});
    ++next_frame_;
}

void MatchExecutorRtl::send(std::uint64_t c) {
    sent_ = true;
    if (open_.empty()) {
        SC_REPORT_ERROR(name(), "the RTL sent a word outside a frame");
        return;
    }
    const OpenFrame frame = open_.front();
    const bool end = out_.tx_end_of_frame;
    if (!tx_.try_push({out_.tx_data, frame.frame, end})) {
        SC_REPORT_ERROR(name(), "the Tx FIFO refused a word while it had room");
    }
    cycle_events_.push_back(
        {frame.frame, end ? CosimEvent::Kind::End : CosimEvent::Kind::Word, out_.tx_data, c});
    if (end) {
        stats_.stage(basename(), frame.frame, pl_.at(frame.start), pl_.at(c));
        stats_.frame_value(frame.frame, "match_iterations",
                           static_cast<std::uint64_t>(frame.iterations));
        open_.pop_front();
    }
}

// A finished cycle's events to the comparison, a frame's start after the words: the order in which
// the TLM model, one process, reports them (a frame ends, then the next one starts).
void MatchExecutorRtl::flush_events() {
    for (const CosimEvent& e : cycle_events_)
        if (e.kind != CosimEvent::Kind::Start) comparison_.rtl(e);
    for (const CosimEvent& e : cycle_events_)
        if (e.kind == CosimEvent::Kind::Start) comparison_.rtl(e);
    cycle_events_.clear();
}

// Cycle c's figures from its last evaluation: the FSM state, iterations, busy and stall time.
void MatchExecutorRtl::account(std::uint64_t c) {
    const std::uint32_t s = out_.fsm_state;
    if (s != previous_state_) fsm_.set(s, pl_.at(c));
    // Busy time is booked at every iteration's end, as the TLM model books it.
    if (busy_ && previous_state_ == kClear && s != kClear) {
        activity_.add(pl_.at(busy_since_), pl_.at(c));
        busy_since_ = c;
    }
    if (s == kLoad && previous_state_ != kLoad && !open_.empty()) {
        OpenFrame& working = open_.back();  // an older open frame only waits for its end word
        iteration_.set(static_cast<std::uint64_t>(working.iterations++), pl_.at(c));
    }
    previous_state_ = s;
    const bool stalled = s == kTransport && out_.tx_valid && !in_.tx_ready;
    if (stalled && !stalled_) stall_since_ = c;
    if (!stalled && stalled_) stats_.stall(basename(), "tx_fifo", pl_.at(c) - pl_.at(stall_since_));
    stalled_ = stalled;
    const bool busy = s != kIdle && !stalled;
    if (busy && !busy_) busy_since_ = c;
    if (!busy && busy_) activity_.add(pl_.at(busy_since_), pl_.at(c));
    busy_ = busy;
}

// The last cycle's events, then what the stop cut in it.
void MatchExecutorRtl::end_of_simulation() {
    flush_events();
    comparison_.finish(pl_.now_edge());
}

MultiBuffer::FrameSections MatchExecutorRtl::wait_frame(int k) {
    MultiBuffer::FrameSections f;
    while (!mb_.frame_complete(k, f)) sc_core::wait(mb_.changed_event());
    return f;
}

std::vector<Feature> MatchExecutorRtl::records(int section) {
    if (section < 0) return {};
    return mb_.records(section);
}

void MatchExecutorRtl::frame_started(int k, std::uint64_t cycle) {
    comparison_.tlm({k, CosimEvent::Kind::Start, 0, cycle});
}

// The copy of the Tx FIFO: as deep as the SoC's, and drained when it is (a word the DMA took
// before the reference sent its own is owed).
void MatchExecutorRtl::push(const TxWord& w) {
    if (mirror_debt_ > 0) {
        --mirror_debt_;
    } else {
        while (mirror_level_ >= tx_depth_) sc_core::wait(mirror_room_);
        ++mirror_level_;
    }
    comparison_.tlm(
        {w.frame, w.eof ? CosimEvent::Kind::End : CosimEvent::Kind::Word, w.word, pl_.now_edge()});
}

void MatchExecutorRtl::popped() {
    if (mirror_level_ > 0) {
        --mirror_level_;
        mirror_room_.notify(sc_core::SC_ZERO_TIME);  // as a FIFO's read event: the next delta
    } else {
        ++mirror_debt_;
    }
}

void MatchExecutorRtl::unused_b_transport(tlm::tlm_generic_payload& p, sc_core::sc_time&) {
    p.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
}

}  // namespace binofeat::model
