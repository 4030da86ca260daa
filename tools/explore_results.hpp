// binofeat-explore's design points and their table: each point's folder, the command that runs
// it, whether it is done, and the row of results.csv / results.json it makes. docs/explore.md.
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
};

// Safe as a folder name: the index and the key=value pairs joined by '_'.
std::string point_name(std::size_t index,
                       const std::vector<std::pair<std::string, std::string>>& set);

// The point's recorded exit code; none if it has not finished (no or an empty exit_code).
std::optional<int> exit_code(const Point& p);
// Stopped by a signal (binofeat-sim's 129/130/143, or the shell's 128+N for a simulator that
// signal N ended), or never finished (no exit_code): run again on resume.
bool interrupted(const std::optional<int>& code);
// Has an exit code that is not an interruption: not run again.
bool done(const Point& p);

// The figures of one point as a row: the swept values, exit_code, status ("interrupted",
// "failed": no stats.json or exit code 2, else stats.json's), reason, and the figures.
Json row_of(const Point& p);
// DIR/results.json and DIR/results.csv (written whole), one row per point that has started (has
// its folder); returns the rows.
Json write_results(const std::string& out, const std::vector<Point>& points);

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
