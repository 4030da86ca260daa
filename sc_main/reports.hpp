// What a finished run reports: stats.json (docs/reading_results.md) and config.cfg in the output
// set, the baseline --write-baseline stores, the console summary (its first line is the status)
// and the comparison with --baseline. None of them throws: a failure comes back as its one-line
// message (run.hpp says why).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/performance.hpp"
#include "common/resources.hpp"
#include "options.hpp"
#include "run.hpp"

namespace binofeat::sim {

// The figures of a finished run, gathered once for every report.
struct RunFigures {
    nlohmann::ordered_json stats;  // stats.json but its "frames" and "ddr_timeline"
    model::Performance performance;
    std::uint64_t cycles = 0;  // the PL cycles simulated
    double wall_seconds = 0;
    std::vector<std::string> cut_short;  // the inputs cut short (a truncated video), one line each
    // What the design point costs in FPGA resources (docs/resources.md), and the columns in
    // which it exceeds the device.
    model::Resources used;
    model::Device device;
    std::vector<std::string> exceeded;
};

RunFigures gather_figures(const RunSpec& spec, const Run& run, const RunEnd& end);

// Writes stats.json and config.cfg ("# The effective parameters of: `command`") into the
// staging folder and, with --write-baseline, the new baseline beside its place; then puts the
// set in --out's place, and the DDR trace (--ddr-trace, written as the run went) and the
// baseline in theirs. "" when all is in place; otherwise what failed (the output folder, the
// earlier trace and baseline are then as they were, unless the failure came after the folder's
// replacement).
std::string write_output_set(const RunSpec& spec, Run& run, const RunFigures& figures,
                             const std::string& command);

// The summary on stdout, then a warning on stderr for each input cut short.
void print_summary(const RunSpec& spec, const Run& run, const RunFigures& figures);

// With --baseline: whether every figure is within the stored baseline's tolerance, said on
// stdout (with the table of the figures that moved) and, when one moved, on stderr. True
// without --baseline.
bool within_baseline(const RunSpec& spec, const RunFigures& figures);

}  // namespace binofeat::sim
