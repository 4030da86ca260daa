// binofeat-explore's design points and their table: each point's folder, the command that runs
// it, the key that says whether its results are those of what would run now, the row of
// results.csv / results.json it makes, and the answer to the sweep's question (--goal,
// --minimize). docs/explore.md.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace binofeat::explore {

using Json = nlohmann::ordered_json;

struct Point {
    std::string name;                                      // folder under DIR/points
    std::vector<std::pair<std::string, std::string>> set;  // the swept values
    std::string dir, command;
    std::string key;  // DIR/points/<name>/point.json as this run would write it
};

// Safe as a folder name: the index and the key=value pairs joined by '_'.
std::string point_name(std::size_t index,
                       const std::vector<std::pair<std::string, std::string>>& set);

// What every point of a sweep shares and its results depend on: the simulator's identity, the
// effective parameters of the base configuration, --frames, --sim-args and the identity of
// every input file they name.
struct Setup {
    Json simulator;   // {"path", "bytes", "fnv1a64"}
    Json parameters;  // every effective parameter: name -> value
    std::string frames, sim_args;
    Json inputs;  // [{"path", "bytes", "mtime_ns"}]
};
// The setup of a sweep: the simulator `sim` (its size and content hash), the effective
// parameters of binofeat-sim's stats.json `stats` (one frame of the first point), --frames,
// --sim-args, and every file they name (a word of --sim-args or a parameter's value that is a
// file) by size and modification time.
Setup setup_of(const std::string& sim, const Json& stats, const std::string& frames,
               const std::string& sim_args);
// The point's key: the setup with the point's swept values in its parameters (compact JSON).
std::string point_key(const Setup& setup, const Point& p);
// Why the point's stored point.json is not its key ("" when it is): the parameters that differ
// ("algo.threshold 5 -> 6"), the simulator, --frames, --sim-args, an input file, or no
// point.json.
std::string key_change(const Point& p);

// "3 points re-run: the configuration changed (algo.threshold 5 -> 6)": the points' reasons
// (key_change, or "interrupted"), grouped.
std::string rerun_line(const std::vector<std::string>& reasons);

// The point's recorded exit code; none if it has not finished (no or an empty exit_code).
std::optional<int> exit_code(const Point& p);
// Stopped by a signal (binofeat-sim's 129/130/143, or the shell's 128+N for a simulator that
// signal N ended), or never finished (no exit_code): run again on resume.
bool interrupted(const std::optional<int>& code);
// Its point.json is its key and it has an exit code that is not an interruption: not run again.
bool done(const Point& p);

// The figures of one binofeat-sim stats.json, as columns of the table.
Json figures_of(const Json& stats);
// The figures every row with stats.json has, whatever the simulated SoC (the per-block ones are
// found by running one frame, binofeat_explore.cpp).
std::vector<std::string> standard_figures();
// The row of one point: the swept values, exit_code, status ("interrupted", "failed": no
// stats.json or exit code 2, else stats.json's), reason, and the figures.
Json row_of(const Point& p);
// One row per point that has started with its current key (its folder holds a point.json equal
// to its key).
Json gather(const std::vector<Point>& points);

// --goal FIGURE OP NUMBER, OP one of >=, <=, >, <, == (== within a relative 1e-9).
struct Goal {
    std::string text, figure, op;
    double target = 0;
    bool met(double value) const;
    // How far `value` is from meeting the goal, relative to the target (0 when met).
    double shortfall(double value) const;
};
Goal parse_goal(const std::string& text);

// The sweep's question: among the ok points that meet every goal, the one with the least
// `minimize` (ties, and without --minimize: the first in grid order).
struct Question {
    std::vector<Goal> goals;
    std::string minimize;
    bool asked() const { return !goals.empty() || !minimize.empty(); }
};
// Throws "OPTION: unknown figure 'NAME' (close names: ...)" unless `figure` is in `known`.
void check_figure(const std::string& figure, const std::string& option,
                  const std::vector<std::string>& known);

struct Answer {
    Json answer;   // {"point", "values", "figures"} or null
    Json reason;   // why there is none (a sentence), or null
    Json nearest;  // without an answer: the points nearest to qualifying, what each missed
    std::size_t qualifying = 0;
    std::string line;  // the console's "answer: ..." line
};
// The answer among `rows` of a grid of `points` points (the ones without a row have not run).
Answer answer_of(const Json& rows, const std::vector<std::string>& axes, const Question& q,
                 std::size_t points);

// DIR/results.json ({"points", "axes", "goals", "minimize", "answer", "answer_reason",
// "nearest"}) and DIR/results.csv (the rows), written whole.
void write_results(const std::string& out, const Json& rows, const std::vector<std::string>& axes,
                   const Question& q, const Answer& answer);

// The points by status: ok, degraded, failed, interrupted, the other statuses by name, and the
// points that did not run.
struct Summary {
    std::size_t ok = 0, degraded = 0, failed = 0, interrupted = 0, not_run = 0;
    std::map<std::string, std::size_t> other;
    std::string line(std::size_t points) const;
};
Summary summarise(const Json& rows, std::size_t points);

std::string number_text(double v);
bool parse_number(const std::string& text, double& v);

}  // namespace binofeat::explore
