// Regression baselines: the figures of a run (from its stats.json) as a flat table of named
// numbers, stored with a tolerance each, and the comparison of a run with a baseline (or of
// two runs) as a table of what moved. binofeat-sim --baseline / --write-baseline and
// binofeat-compare use it; docs/baselines.md describes the file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace binofeat::baseline {

using Json = nlohmann::ordered_json;

// binofeat-sim --baseline and binofeat-compare exit with this when a figure moved outside its
// tolerance (0 when none did, 2 when a file is not a run or a baseline).
constexpr int kExitMoved = 4;

// "" if `baseline` is a baseline (an object whose "figures" object holds one {"value",
// "tolerance"} object per figure, and whose "figure_patterns", if it has them, are an array of
// strings); otherwise what is wrong, worded to follow the file's name:
// "is a JSON array, not a baseline (docs/baselines.md)".
std::string problem(const Json& baseline);
// "" if `stats` is a run's stats.json (an object with a "status" string and a
// "simulated_cycles" number); otherwise what is wrong, worded as problem()'s.
std::string run_problem(const Json& stats);

// The figures a baseline guards, by name ("fps", "stages.rectifier.busy_cycles", ...): numbers,
// and the status as a string.
Json figures(const Json& stats);

// A baseline of `stats`: every figure with its relative tolerance, 0 (exact: the model is
// deterministic; loosen a figure by editing its tolerance in the file), and the command that
// made it.
Json make(const Json& stats, const std::string& command);
// A baseline of the figures of `stats` that `figure_patterns` choose, with the tolerances of
// `tolerance_specs` (binofeat-sim --write-baseline --figures / --tolerance):
// - each figure pattern is a comma-separated list of fnmatch globs over the names figures()
//   gives ("fps,latency_cycles.*"); none: every figure, as the 2-argument make(). The globs are
//   stored as the baseline's "figure_patterns", so that a comparison leaves out the figures they
//   do not choose.
// - each tolerance spec is "PATTERNS=REL" (globs as above, REL a relative tolerance >= 0,
//   "*=0.01"); a later spec overrides an earlier one for the figures it matches; a figure no
//   spec matches is exact. A tolerance on a figure that is not a number (status, bottleneck,
//   steady_state) is ignored: those compare exactly.
// Throws std::invalid_argument (one line, naming the option and the pattern or spec) for a
// figure pattern that matches no figure, and for a tolerance spec that is malformed, has a REL
// that is not a finite number >= 0, or matches no figure the baseline keeps.
Json make(const Json& stats, const std::string& command,
          const std::vector<std::string>& figure_patterns,
          const std::vector<std::string>& tolerance_specs);

struct Row {
    std::string name;
    std::string expected, actual;  // as printed
    std::string change;            // actual against expected in % ("-27.9 %"); "-" if none
    double tolerance = 0;          // relative; 0: exact
    bool ok = true;
};

// Every figure of `baseline` against `stats`' (a figure missing on either side is a failure;
// with the baseline's "figure_patterns", only the figures they match count).
std::vector<Row> compare(const Json& baseline, const Json& stats);
// Two runs' stats.json, figure by figure, exact.
std::vector<Row> compare_runs(const Json& a, const Json& b);
// Two files, each a run's stats.json or a baseline, figure by figure: A's figures are the
// expected ones; the tolerances are A's if A is a baseline, else B's if B is one, else exact.
// Only the figures that every baseline's "figure_patterns" match count.
std::vector<Row> compare_files(const Json& a, const Json& b);

// The rows that moved (all rows with `all`) as an aligned table (figure, baseline, actual,
// change in %, tolerance, verdict); "" if none.
std::string table(const std::vector<Row>& rows, bool all = false);
bool passed(const std::vector<Row>& rows);

}  // namespace binofeat::baseline
