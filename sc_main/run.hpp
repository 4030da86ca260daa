// One run of the SoC as a RunSpec describes it: the input, the tracer, the output set being
// staged (output_set.hpp), the result files and the SoC, then the simulation with its progress
// line, until the SoC stops itself (docs/timing.md, "When a run stops") or a signal asks it to.
//
// Once the simulation has run, failures travel as values (RunEnd::error, and the reports'
// messages) and sc_main throws them from its own frame: under SystemC's coroutines an exception
// thrown from a deeper frame after the simulation trips AddressSanitizer's false stack reports
// (src/io/files.hpp, PendingFile).
#pragma once

#include <tbb/global_control.h>

#include <memory>
#include <optional>
#include <string>

#include "accuracy.hpp"
#include "ddr_trace.hpp"
#include "io/frame_source.hpp"
#include "options.hpp"
#include "output_set.hpp"
#include "result_files.hpp"
#include "soc.hpp"

namespace binofeat::sim {

// SIGINT, SIGTERM, SIGHUP (cli::watch_stop_signals' handler): the first asks the run to stop at
// the next frame boundary; a second one, or any once the simulation is over (the files are being
// written), stops at once and leaves the output folder as it was (or, once replaced, as this run
// wrote it). They are taken by the watcher thread, whatever threads the libraries started
// (docs/signals.md), so none lands in the middle of replacing the output folder.
void on_stop_signal(int signal_number);
// The signal that stopped the run at a frame boundary (0: none).
int stop_signal();

// How the simulation ended, besides the SoC's status.
struct RunEnd {
    // Why the run cannot be reported ("" if it can): the simulation failed, or it ended as
    // asked before the trace window it was to write. The output folder is then left as it was.
    std::string error;
    bool trace_reached = true;  // false: the watchdog or a signal stopped it before the window
    double wall_seconds = 0;
    double simulation_thread_cpu_seconds = 0;  // the simulation thread's own CPU time
};

class Run {
  public:
    // Opens the input, checks the configuration, stages the output folder and builds the SoC;
    // throws ParamError or InputError with a one-line message on the first problem (nothing is
    // written then). `spec` outlives the run.
    explicit Run(RunSpec& spec);
    Run(const Run&) = delete;
    Run& operator=(const Run&) = delete;

    // Simulates until the SoC stops, then writes what is still open (the results, the trace).
    // Throws nothing: see above.
    RunEnd simulate();

    const model::Soc& soc() const { return *soc_; }
    const FrameSource& source() const { return *source_; }
    const model::Tracer& tracer() const { return tracer_; }
    const ResultFiles& results() const { return *results_; }
    OutputSet& output() { return *output_; }
    // Null without --accuracy.
    const AccuracyCounter* accuracy() const { return accuracy_ ? &*accuracy_ : nullptr; }
    // Null without --ddr-trace.
    DdrTraceFiles* ddr_trace() { return ddr_trace_ ? &*ddr_trace_ : nullptr; }
    const DdrTraceFiles* ddr_trace() const { return ddr_trace_ ? &*ddr_trace_ : nullptr; }

  private:
    // The trace's window (PL cycles or processed frames) and blocks, as --vcd and its options
    // ask.
    void enable_trace();
    // How long the run goes; refuses a --vcd-frames window past the frames the input holds.
    model::RunLength run_length() const;
    // The error for a trace window that a run which ended as asked never reached ("" if there is
    // none: the window was reached, or the watchdog or a signal stopped the run).
    std::string unreached_trace_window(bool trace_reached) const;

    const RunSpec& spec_;
    // --threads 1: no thread but this one, in the scene generator's parallel loops too.
    std::optional<tbb::global_control> one_thread_;
    std::unique_ptr<FrameSource> source_;
    model::Tracer tracer_;
    std::optional<DdrTraceFiles> ddr_trace_;  // outlives the SoC, whose memory tells it
    std::optional<OutputSet> output_;
    std::optional<ResultFiles> results_;
    std::unique_ptr<model::Soc> soc_;
    std::optional<AccuracyCounter> accuracy_;
};

}  // namespace binofeat::sim
