// binofeat-sim: builds the SoC from a configuration, runs it for --frames processed frames (or
// until the figures converge, or the input ends) and writes stats.json, features.csv,
// matches.csv, ethernet.pcap (and trace.vcd) into --out DIR. Exit status: 0 the run finished
// (ok, degraded or unconverged; 6 for the last two with --strict), 2 bad input or configuration
// (nothing written), 3 the watchdog stopped a run that could not keep up or stalled
// (everything measured until then is written, with its status and reason), 4 a figure moved
// outside its baseline, 130 / 143 / 129 interrupted by SIGINT / SIGTERM /
// SIGHUP (the frames done are written, status "interrupted"; a second signal leaves --out as it
// was). The output folder is replaced as a whole when the run ends (output_set.hpp).
//
// The parts, in the order they act: options.hpp (the command line into a RunSpec), run.hpp (the
// SoC built and simulated), reports.hpp (stats.json, config.cfg, the baseline, the summary).
#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <systemc>

#include "baseline.hpp"
#include "cli.hpp"
#include "io/io.hpp"
#include "options.hpp"
#include "reports.hpp"
#include "run.hpp"
#include "stop_signals.hpp"

using namespace binofeat;
using namespace binofeat::sim;

namespace {

constexpr int kExitWatchdog = 3;
constexpr int kExitStrict = 6;  // --strict: the run completed but is degraded or unconverged

// The command line as config.cfg and a baseline record it.
std::string command_line(int argc, char** argv) {
    std::string command = "binofeat-sim";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    return command;
}

// The exit status of a run whose reports are written, said on stderr unless it is 0.
int exit_status(const RunSpec& spec, const model::Soc& soc) {
    if (soc.status == "interrupted") {
        std::fprintf(stderr, "%s: interrupted by %s after %d frames; their figures are in %s\n",
                     kProgramName, cli::signal_name(stop_signal()), soc.stats.frames_done(),
                     spec.output_folder.c_str());
        return 128 + stop_signal();
    }
    if (!soc.completed()) {
        std::fprintf(stderr, "%s: %s: %s (figures so far in %s/stats.json)\n", kProgramName,
                     soc.status.c_str(), soc.reason.c_str(), spec.output_folder.c_str());
        return kExitWatchdog;
    }
    if (soc.status != "ok" && spec.strict) {
        std::fprintf(stderr, "%s: --strict: the run is %s: %s\n", kProgramName, soc.status.c_str(),
                     soc.reason.c_str());
        return kExitStrict;
    }
    return 0;
}

}  // namespace

int sc_main(int argc, char** argv) {
    try {
        RunSpec spec;
        if (parse_options(argc, argv, spec) == Parsed::kPrinted) return 0;
        Run run(spec);
        // From here on a failure comes back as a message, thrown from this frame (run.hpp).
        const RunEnd end = run.simulate();
        if (!end.error.empty()) throw InputError(end.error);
        const RunFigures figures = gather_figures(spec, run, end);
        if (const std::string error =
                write_output_set(spec, run, figures, command_line(argc, argv));
            !error.empty())
            throw InputError(error);
        print_summary(spec, run, figures);
        if (!within_baseline(spec, figures)) return baseline::kExitMoved;
        return exit_status(spec, run.soc());
    } catch (const std::exception& e) {
        // The output folder is as it was: the staging folder went with the OutputSet.
        return cli::fail(kProgramName, e.what());
    }
}

// The program owns main: SystemC reads SYSTEMC_DISABLE_COPYRIGHT_MESSAGE when its kernel is first
// created, before sc_main runs, so the banner is switched off here (stderr carries only the
// program's own one-line messages).
int main(int argc, char** argv) {
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0);
    // Frames come and go at a few hundred kilobytes each: glibc would give such blocks back to
    // the system and fault them in again, page by page (docs/speed.md). Kept in the process,
    // they are reused; the peak is the same.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    try {
        cli::watch_stop_signals(on_stop_signal);  // before the program's own threads
    } catch (const std::exception& e) {
        return cli::fail(kProgramName, e.what());
    }
    return sc_core::sc_elab_and_sim(argc, argv);
}
