#include "soc.hpp"

#include <algorithm>

#include "io/calibration.hpp"
#include "io/params.hpp"

namespace binofeat::model {

namespace {
// --frames auto: the figures are tested for convergence from this many finished frames on.
constexpr int kAutoMinFrames = 8;
}  // namespace

Soc::Soc(sc_core::sc_module_name name, const SocConfig& cfg, FrameSource& source, RunLength length,
         Tracer& tracer, ResultSink& results, int threads)
    : sc_module(name),
      stats(sc_core::sc_time(1e6 / cfg.pl_clock_mhz, sc_core::SC_PS)),
      cfg_(cfg),
      length_(std::move(length)),
      pl_(cfg.pl_clock_mhz),
      irq_("irq"),
      tracer_(tracer) {
    if (source.width() != cfg.width || source.height() != cfg.height) {
        throw InputError("input is " + std::to_string(source.width()) + "x" +
                         std::to_string(source.height()) + " but soc.width x soc.height is " +
                         std::to_string(cfg.width) + "x" + std::to_string(cfg.height) + " (" +
                         source.describe() + "; set soc.width and soc.height to match)");
    }
    if (source.cameras() < cfg.cameras()) {
        throw InputError("binocular mode needs a right camera input (" + source.describe() + ")");
    }
    if (cfg.rectifier.calib.empty()) {
        maps_[0] = maps_[1] = RectifyMap::identity(cfg.width, cfg.height, cfg.rectifier.frac_bits);
    } else {
        StereoMaps m =
            load_stereo_maps(cfg.rectifier.calib, cfg.width, cfg.height, cfg.rectifier.frac_bits);
        maps_[0] = std::move(m.left);
        maps_[1] = std::move(m.right);
    }
    if (threads > 1) {
        const RectifyMap* maps[2] = {&maps_[0], &maps_[1]};
        // The cycle-level twin extracts on its own: its workers only read ahead. A run of a
        // fixed length reads no further ahead than the frame in flight at its end (trigger-mode
        // cameras take one frame each; free-running ones read what they skip past that
        // themselves).
        const int end = length_.until_steady ? -1 : length_.frames + 1;
        work_ = std::make_unique<FrameWork>(source, maps, cfg.algo.extractor, !cfg.check_mode,
                                            threads, 4, end);
    }
    build_memory();
    build_sensors(work_ ? work_->source() : source);
    build_chain(results);
    connect();
    set_watchdog();
    SC_HAS_PROCESS(Soc);
    SC_THREAD(control);
}

// The DDR with the rectification LUTs a real map needs (unless they are held on chip), and the
// frame buffers' bank state.
void Soc::build_memory() {
    address_map_.frame_bytes = static_cast<std::uint64_t>(cfg_.width) * cfg_.height;
    address_map_.banks = cfg_.frame_buffers.banks;
    address_map_.result_bytes = static_cast<std::uint64_t>(cfg_.dma.ring_bytes);
    const int cams = cfg_.cameras();
    std::vector<std::uint8_t> luts[2];
    if (cfg_.rectifier.map == "lut_ddr") {
        for (int c = 0; c < cams; ++c)
            if (!maps_[c].is_identity()) luts[c] = pack_lut(maps_[c]);
        address_map_.lut_bytes = std::max(luts[0].size(), luts[1].size());
    }
    ddr = make_ddr("ddr", pl_, cfg_.ddr, address_map_, stats, tracer_);
    for (int c = 0; c < cams; ++c) ddr->preload(address_map_.lut(c), luts[c]);
    frame_buffers =
        std::make_unique<FrameBuffers>("frame_buffers", cfg_.frame_buffers, cams, stats, tracer_);
}

// The cameras and their captures, each capture on its HP port (S_AXI_HP0, S_AXI_HP1).
void Soc::build_sensors(FrameSource& frames) {
    const int cams = cfg_.cameras();
    const char* hp[] = {"S_AXI_HP0", "S_AXI_HP1"};
    for (int c = 0; c < cams; ++c) {
        const std::string side = c ? "R" : "L";
        camera[c] = std::make_unique<Camera>(("camera_" + side).c_str(), c, cfg_.camera, cfg_.width,
                                             cfg_.height, frames, stats, tracer_);
        capture[c] = std::make_unique<Capture>(("capture_" + side).c_str(), c, cfg_.capture,
                                               cfg_.width, cfg_.camera.triggered(),
                                               cfg_.arm.reg_access_cycles, axi_port(cfg_.ddr), pl_,
                                               address_map_, *frame_buffers, stats, tracer_);
        camera[c]->cam2cap.bind(capture[c]->cam2cap);
        ddr->add_port(hp[c], "capture_" + side);
        capture[c]->cap2ddr.bind(ddr->axi);
        // One sensor-enable line for both cameras: they start on the same pixel-clock edge,
        // once every capture block has been enabled.
        capture[c]->on_enable = [this, cams] {
            if (++captures_enabled_ < cams) return;
            for (int k = 0; k < cams; ++k) camera[k]->enable();
        };
    }
    // One trigger line for both sensors, driven by the left capture.
    capture[0]->on_trigger = [this, cams] {
        for (int k = 0; k < cams; ++k) camera[k]->trigger();
    };
    camera[0]->on_input_end = [this](int n) {
        input_frames_ = n;
        input_end_.notify(sc_core::SC_ZERO_TIME);
    };
}

// The processing chain (rectifier, multi buffer, feature extractor, match executor with its Tx
// FIFO) and what follows it (DMA, ARM, Ethernet). The check mode is chosen here, once: with the
// twins' clock, each factory builds its block's cycle-level twin.
void Soc::build_chain(ResultSink& results) {
    // What the blocks take from the others: the HP ports' shape (the DDR's), and the time the
    // processor takes for an AXI-Lite access to a block's registers (the ARM's).
    const AxiPort port = axi_port(cfg_.ddr);
    const int register_access_cycles = cfg_.arm.reg_access_cycles;
    const bool rtl = cfg_.match_executor.implementation == "rtl";
    const bool feature_rtl = cfg_.feature_extractor.implementation == "rtl";
    if (cfg_.check_mode || rtl || feature_rtl)
        twin_clock_ = std::make_unique<ClockTick>("pl_clock", pl_.period());
    const ClockTick* twin = cfg_.check_mode ? twin_clock_.get() : nullptr;
    const RectifyMap* maps[2] = {&maps_[0], &maps_[1]};
    rectifier = make_rectifier("rectifier", cfg_.rectifier, cfg_.width, cfg_.height, cfg_.cameras(),
                               cfg_.feature_extractor.count, port, pl_, address_map_,
                               *frame_buffers, maps, stats, tracer_, twin);
    // A section holds algo.max_records key-point records.
    multi_buffer = std::make_unique<MultiBuffer>(
        "multi_buffer", cfg_.algo.max_records, cfg_.binocular(), stats, tracer_,
        [&results](ImageFeatures&& f) { results.image_features(std::move(f)); });
    ExpectedImages expected;
    if (work_) expected = [this](int camera, int n) { return work_->expected(camera, n); };
    if (!cfg_.check_mode) rectifier->use_expected(expected);
    feature_extractor =
        make_feature_extractor("feature_extractor", cfg_.feature_extractor, cfg_.width, cfg_.height,
                               cfg_.algo.extractor, pl_, twin, *rectifier, *multi_buffer, stats,
                               tracer_, expected, feature_rtl ? twin_clock_.get() : nullptr);
    tx_fifo = std::make_unique<TxFifo>("tx_fifo", cfg_.tx_fifo.depth, stats, tracer_);
    MatchExecutorSurroundings surroundings;
    surroundings.binocular = cfg_.binocular();
    surroundings.coordinate_bits = cfg_.coordinate_bits;
    surroundings.register_access_cycles = register_access_cycles;
    surroundings.injected_cycles = cfg_.check_inject_cycles;
    surroundings.section_records = cfg_.algo.max_records;
    surroundings.tx_depth = cfg_.tx_fifo.depth;
    surroundings.twin_clock = twin;
    surroundings.rtl_clock = rtl ? twin_clock_.get() : nullptr;
    match_executor = make_match_executor("match_executor", cfg_.match_executor, surroundings, pl_,
                                         *multi_buffer, *tx_fifo, stats, tracer_);
    dma = std::make_unique<Dma>("dma", cfg_.dma, register_access_cycles, port, pl_, *tx_fifo, stats,
                                tracer_);
    // The driver's constants: the thresholds it programs, the cameras it enables, the result
    // ring it reads and the UDP payload it fills (its size, and its version by the result
    // words' coordinate width).
    const ArmSoftware software{cfg_.algo.match, cfg_.binocular(),
                               static_cast<std::uint64_t>(cfg_.dma.ring_bytes),
                               cfg_.ethernet.max_payload, cfg_.coordinate_bits};
    arm = std::make_unique<Arm>("arm", cfg_.arm, software, port, pl_, stats, tracer_);
    ethernet = std::make_unique<EthernetMac>("ethernet", cfg_.ethernet, stats, tracer_);
    ethernet->on_sent = [&results](PcapRecord&& r) { results.packet(std::move(r)); };
}

// The memory-mapped links: the other masters on their DDR ports (S_AXI_HP2, S_AXI_HP3, the
// processor's), the multi buffer's two ports, the registers, the MAC and the interrupt.
void Soc::connect() {
    ddr->add_port("S_AXI_HP2", "rectifier");
    rectifier->rect2ddr.bind(ddr->axi);
    feature_extractor->fe2mb_socket().bind(multi_buffer->fe2mb);
    match_executor->mb2me_socket().bind(multi_buffer->mb2me);
    ddr->add_port("S_AXI_HP3", "dma");
    dma->dma2ddr.bind(ddr->axi);
    ddr->add_port("cpu", "arm");
    arm->arm2ddr.bind(ddr->axi);
    arm->arm2dma.bind(dma->regs);
    arm->arm2me.bind(match_executor->regs_socket());
    arm->arm2cap_l.bind(capture[0]->regs);
    if (cfg_.cameras() > 1) {
        arm->arm2cap_r.bind(capture[1]->regs);
    } else {
        no_regs_ = std::make_unique<tlm_utils::simple_target_socket<Soc>>("no_regs");
        no_regs_->register_b_transport(this, &Soc::no_regs);
        arm->arm2cap_r.bind(*no_regs_);
    }
    arm->arm2eth.bind(ethernet->arm2eth);
    dma->irq.bind(irq_);
    arm->irq.bind(irq_);
}

// The idle watchdog's span: four times the longer of a camera frame and the extractor's work on
// a frame, unless set. The tracer allows the same span for a change to arrive after its time
// (at least: it grows with the longest frame latency, advance_trace).
void Soc::set_watchdog() {
    const double camera_ps =
        static_cast<double>(camera[0]->frame_period_pclk()) * 1e6 / cfg_.camera.pclk_mhz;
    const double extractor_ps = static_cast<double>(cfg_.cameras()) / cfg_.feature_extractor.count *
                                cfg_.width * cfg_.height * static_cast<double>(stats.pl_ps());
    trace_lag_ps_ = static_cast<std::uint64_t>(4 * std::max(camera_ps, extractor_ps));
    watchdog_ps_ = cfg_.watchdog_cycles > 0
                       ? static_cast<std::uint64_t>(cfg_.watchdog_cycles) * stats.pl_ps()
                       : trace_lag_ps_;
}

std::vector<std::string> Soc::blocks() const {
    std::vector<std::string> b = {"camera_L"};
    if (cfg_.binocular()) b.push_back("camera_R");
    b.push_back("capture_L");
    if (cfg_.binocular()) b.push_back("capture_R");
    for (const char* n :
         {"ddr", "rectifier", "feature_extractor", "match_executor", "dma", "arm", "ethernet"})
        b.push_back(n);
    return b;
}

Performance Soc::performance() const {
    return analyse(stats, cfg_.pl_clock_mhz, blocks());
}

std::vector<Soc::Loss> Soc::losses() const {
    const auto n = [this](const char* k) { return stats.counter(k); };
    const std::uint64_t lines = n("capture_L.lost_lines") + n("capture_R.lost_lines");
    const std::vector<Loss> all = {
        {"camera_frames_no_bank", n("frames_dropped_no_bank"), "camera frames without a free bank"},
        {"camera_frames_overwritten", n("frames_overwritten"), "camera frames overwritten"},
        {"camera_frames_overflow", n("frames_dropped_overflow"),
         "camera frames lost to a capture overflow"},
        {"capture_lost_lines", lines, "capture lines"},
        {"records", n("records_dropped"), "key-point records (full multi-buffer section)"},
        {"results", n("dma.results_dropped"), "results (result ring)"}};
    std::vector<Loss> out;
    for (const Loss& l : all)
        if (l.count > 0) out.push_back({l.kind, l.count, std::to_string(l.count) + " " + l.what});
    return out;
}

void Soc::stop(const std::string& st, const std::string& why) {
    status = st;
    reason = why;
    const std::vector<Loss> lost = losses();
    if (!lost.empty()) {
        if (status == "ok" || status == "unconverged") status = "degraded";
        reason += "; lost ";
        for (std::size_t i = 0; i < lost.size(); ++i) reason += (i ? ", " : "") + lost[i].what;
    }
    sc_core::sc_stop();
}

// Ends the run when its length is reached, the input is used up, or the watchdog fires.
void Soc::control() {
    const sc_core::sc_time idle(static_cast<double>(watchdog_ps_), sc_core::SC_PS);
    const std::uint64_t idle_cycles = stats.cycles(watchdog_ps_);
    int done_before = 0;
    while (true) {
        sc_core::wait(idle / 4, stats.progress | input_end_);
        advance_trace();
        const int done = stats.frames_done();
        // A signal ends the run when a frame has just finished (the output is a set of whole
        // frames).
        if (length_.interrupted && done > done_before && length_.interrupted()) {
            stop("interrupted", "stopped by a signal after " + std::to_string(done) + " frames");
            return;
        }
        done_before = done;
        if (length_.until_steady && done >= kAutoMinFrames && performance().steady_state) {
            stop("ok", "steady state reached after " + std::to_string(done) + " frames");
            return;
        }
        if (done >= length_.frames) {
            if (length_.until_steady) {
                stop("unconverged", "frame cap of " + std::to_string(length_.frames) +
                                        " reached before the figures converged");
            } else {
                stop("ok", std::to_string(done) + " frames processed");
            }
            return;
        }
        if (input_frames_ >= 0 && done + frame_buffers->discarded() >= frame_buffers->admitted()) {
            stop("ok", "input exhausted after " + std::to_string(input_frames_) + " frames");
            return;
        }
        if (stats.lost_since_progress() >= cfg_.watchdog_lost_frames) {
            stop("unsustainable",
                 "the last " + std::to_string(stats.lost_since_progress()) +
                     " frames lost capture lines and no frame advanced a stage: the DDR path or "
                     "the PL clock cannot keep up with the cameras");
            return;
        }
        const std::uint64_t now = sc_core::sc_time_stamp().value();
        if (now > stats.last_activity_ps() + watchdog_ps_) {
            stop("stalled", "no block has worked for " + std::to_string(idle_cycles) + " cycles");
            return;
        }
    }
}

void Soc::advance_trace(bool end) {
    if (!tracer_.enabled()) return;
    const auto& frames = stats.frames();
    auto registered = [&](int k) {
        return k >= 0 && static_cast<std::size_t>(k) < frames.size() &&
               frames[static_cast<std::size_t>(k)].camera_frame >= 0;
    };
    for (; lag_scanned_ < frames.size() && frames[lag_scanned_].done; ++lag_scanned_) {
        const Stats::Frame& f = frames[lag_scanned_];
        trace_lag_ps_ = std::max(trace_lag_ps_, 2 * (f.done_ps - f.first_pixel_ps));
    }
    const std::uint64_t lag = trace_lag_ps_;
    if (tracer_.frame_window()) {
        // --vcd-frames A:B: the window is frame_span(A, B). Frame A's stages start at or after
        // the capture of frame A - 1 began, and all of them are known once frame A has been
        // registered (its captures) and frame B has left through Ethernet (the last stage).
        const int a = tracer_.first_frame(), b = tracer_.last_frame();
        sc_core::sc_time s, e;
        if (!tracer_.window_started()) {
            if (registered(a) && stats.frame_span(a, a, s, e)) {
                tracer_.window_start(s.value());
            } else {
                // The latest frame registered before A bounds A's start: changes before its
                // first stage can be folded into the initial values as the run goes on.
                while (floor_scanned_ + 1 < a && registered(floor_scanned_ + 1)) ++floor_scanned_;
                if (floor_scanned_ >= 0 && stats.frame_span(floor_scanned_, floor_scanned_, s, e))
                    tracer_.window_floor(s.value());
            }
        }
        if (tracer_.window_started() && !tracer_.window_ended() && registered(b) &&
            frames[static_cast<std::size_t>(b)].done && stats.frame_span(a, b, s, e)) {
            tracer_.window_end(e.value());
        }
    }
    if (end) return;
    const std::uint64_t now = sc_core::sc_time_stamp().value();
    const std::uint64_t horizon = now > lag ? now - lag : 0;
    stats.close_before(horizon);
    tracer_.advance(horizon);
}

}  // namespace binofeat::model
