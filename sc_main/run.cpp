#include "run.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>

#include "cli.hpp"
#include "io/frame_work.hpp"
#include "io/io.hpp"
#include "stop_signals.hpp"

namespace binofeat::sim {

namespace {

// Progress to a stream that is not a terminal: a plain line at most this often.
constexpr double kProgressSeconds = 5;

std::atomic<int> g_stop_signal{0};
std::atomic<bool> g_stop_at_once{false};

// The PL clock's period.
sc_core::sc_time pl_period(const model::SocConfig& configuration) {
    return sc_core::sc_time(1e6 / configuration.pl_clock_mhz, sc_core::SC_PS);
}

// The input files, or the generated sequence without them. The configuration is checked once
// the files are open, before the sequence is made to its size.
std::unique_ptr<FrameSource> open_input(RunSpec& spec) {
    const Inputs& inputs = spec.inputs;
    std::unique_ptr<FrameSource> source;
    if (!inputs.images.empty()) {
        source = make_file_source(inputs.images, {});
    } else if (!inputs.left.empty()) {
        source = make_file_source(inputs.left, inputs.right);
    } else if (!inputs.videos.empty()) {
        source =
            make_video_source(inputs.videos[0], inputs.videos.size() > 1 ? inputs.videos[1] : "");
    }
    model::validate(spec.configuration);
    if (spec.accuracy && source)
        throw ParamError("--accuracy needs the generated sequence (its ground truth)");
    if (!source) {
        spec.scene.width = spec.configuration.width;
        spec.scene.height = spec.configuration.height;
        source = make_scene_source(spec.scene, spec.configuration.cameras());
    }
    return source;
}

}  // namespace

void on_stop_signal(int signal_number) {
    if (g_stop_signal == 0 && !g_stop_at_once) {
        g_stop_signal = signal_number;
        std::fprintf(stderr,
                     "binofeat-sim: %s: stopping after the frame in progress (again: at once)\n",
                     cli::signal_name(signal_number));
        return;
    }
    DdrTraceFiles::abandon();
    const bool unchanged = OutputSet::abandon();
    std::fprintf(
        stderr, "binofeat-sim: interrupted by %s; %s\n", cli::signal_name(signal_number),
        unchanged ? "the output folder is unchanged" : "the output folder holds this run's files");
    std::fflush(stderr);
    _exit(128 + signal_number);
}

int stop_signal() {
    return g_stop_signal;
}

Run::Run(RunSpec& spec) : spec_(spec) {
    if (spec.threads == 1) one_thread_.emplace(tbb::global_control::max_allowed_parallelism, 1);
    source_ = open_input(spec);
    enable_trace();
    sc_core::sc_report_handler::set_actions("/IEEE_Std_1666/deprecated", sc_core::SC_DO_NOTHING);
    // The end of a run is ours to report, not the kernel's ("Simulation stopped by user").
    sc_core::sc_report_handler::set_actions("/OSCI/SystemC", sc_core::SC_INFO,
                                            sc_core::SC_DO_NOTHING);
    const model::RunLength length = run_length();
    if (!spec.ddr_trace.empty())
        ddr_trace_.emplace(spec.ddr_trace, spec.configuration.pl_clock_mhz);
    output_.emplace(spec.output_folder);
    results_.emplace(output_->staging(), spec.output_folder);
    soc_ = std::make_unique<model::Soc>("soc", spec.configuration, *source_, length, tracer_,
                                        *results_, spec.threads);
    if (const std::string bad = tracer_.unknown_blocks(); !bad.empty())
        throw ParamError("--vcd-blocks: " + bad);
    if (ddr_trace_) soc_->ddr->observe(&*ddr_trace_);
    if (spec.accuracy) {
        accuracy_.emplace(spec.scene, soc_->stats);
        results_->on_frame = [this](int frame, const std::vector<ImageFeatures>& features,
                                    const std::vector<Match>& matches) {
            accuracy_->add(frame, features, matches);
        };
    }
    if (spec.vcd.enabled) {
        tracer_.open(output_->file("trace.vcd"), spec.output_folder + "/trace.vcd");
        // The RTL's own signals, with match_executor.implementation=rtl (docs/tracing.md).
        soc_->match_executor->trace_rtl(output_->file("match_executor_rtl.vcd"));
        soc_->feature_extractor->trace_rtl(output_->file("feature_extractor_rtl.vcd"));
    }
}

void Run::enable_trace() {
    const VcdOptions& vcd = spec_.vcd;
    if (vcd.first_frame >= 0) {
        tracer_.enable_frames(vcd.blocks, vcd.first_frame, vcd.last_frame);
    } else if (vcd.enabled) {
        const sc_core::sc_time period = pl_period(spec_.configuration);
        model::Tracer::Window window;
        window.start = period * static_cast<double>(vcd.start_cycle);
        if (vcd.end_cycle != VcdOptions::kNoEnd)
            window.end = period * static_cast<double>(vcd.end_cycle);
        tracer_.enable(vcd.blocks, window);
    }
}

model::RunLength Run::run_length() const {
    model::RunLength length;
    length.until_steady = spec_.frames_auto;
    length.frames = spec_.frames_auto      ? spec_.max_frames
                    : spec_.frames > 0     ? spec_.frames
                    : spec_.inputs.files() ? 65535
                                           : 10;
    length.interrupted = [] { return g_stop_signal != 0; };
    // The frames a run can reach, where the input says it before the run.
    const Inputs& inputs = spec_.inputs;
    int reachable = length.frames;
    if (!inputs.images.empty()) reachable = std::min<int>(reachable, inputs.images.size());
    if (!inputs.left.empty())
        reachable = std::min<int>(reachable, std::min(inputs.left.size(), inputs.right.size()));
    const VcdOptions& vcd = spec_.vcd;
    if (vcd.last_frame >= reachable && inputs.videos.empty()) {
        throw ParamError("--vcd-frames " + std::to_string(vcd.first_frame) + ":" +
                         std::to_string(vcd.last_frame) + " is past the run, which has " +
                         std::to_string(reachable) + " frames (0.." +
                         std::to_string(reachable - 1) + ")");
    }
    return length;
}

RunEnd Run::simulate() {
    RunEnd end;
    const auto wall_start = std::chrono::steady_clock::now();
    const std::uint64_t cpu_start = thread_cpu_ns();
    // Run in slices so that long runs show progress; the SoC stops itself.
    // A terminal gets one line rewritten after every slice (and cleared at the end, so the
    // summary's first line is the status); a log or a pipe gets a plain line at most every
    // kProgressSeconds.
    const sc_core::sc_time slice = pl_period(spec_.configuration) * 5e6;
    const bool terminal = isatty(STDERR_FILENO) != 0;
    auto last_line = wall_start;
    try {
        while (!soc_->stopped() && sc_core::sc_get_status() != sc_core::SC_STOPPED) {
            sc_core::sc_start(slice);
            if (spec_.quiet || soc_->stopped()) continue;
            const int done = soc_->stats.frames_done();
            const double milliseconds = sc_core::sc_time_stamp().to_seconds() * 1e3;
            if (terminal) {
                std::fprintf(stderr, "\r%s: %d frames done, %.1f ms simulated", kProgramName, done,
                             milliseconds);
            } else if (const auto now = std::chrono::steady_clock::now();
                       std::chrono::duration<double>(now - last_line).count() >= kProgressSeconds) {
                last_line = now;
                std::fprintf(stderr, "%s: %d frames done, %.1f ms simulated\n", kProgramName, done,
                             milliseconds);
            }
        }
        if (!spec_.quiet && terminal) std::fprintf(stderr, "\r\033[K");
        g_stop_at_once = true;  // from here on a signal leaves the output folder as it was
        soc_->advance_trace(true);
        soc_->stats.flush();
        results_->finish();
        if (ddr_trace_) {
            end.error = ddr_trace_->finish();
            if (!end.error.empty()) return end;
        }
        // A trace window the run never reached: an error when the run ended as asked (nothing
        // is written); a run the watchdog or a signal stopped still writes its set.
        end.trace_reached =
            !spec_.vcd.enabled ||
            (tracer_.finish() && tracer_.figures().start_ps <= sc_core::sc_time_stamp().value());
    } catch (const std::exception& e) {
        end.error = e.what();  // caught in the frame that ran the simulation (run.hpp)
        return end;
    }
    end.error = unreached_trace_window(end.trace_reached);
    if (!end.error.empty()) return end;
    end.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    end.simulation_thread_cpu_seconds = 1e-9 * static_cast<double>(thread_cpu_ns() - cpu_start);
    return end;
}

std::string Run::unreached_trace_window(bool trace_reached) const {
    if (trace_reached || !soc_->completed()) return "";
    const VcdOptions& vcd = spec_.vcd;
    const std::string window = vcd.first_frame >= 0
                                   ? "--vcd-frames " + std::to_string(vcd.first_frame) + ":" +
                                         std::to_string(vcd.last_frame)
                                   : "--vcd-start " + std::to_string(vcd.start_cycle);
    return window + " is past the run, which ended after " +
           std::to_string(soc_->stats.frames_done()) + " frames (cycle " +
           std::to_string(soc_->stats.cycles(sc_core::sc_time_stamp())) + ")";
}

}  // namespace binofeat::sim
