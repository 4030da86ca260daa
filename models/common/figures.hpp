// The figures of stats.json, each with a unit and a one-line description (the gem5 stats model:
// whoever measures a figure describes it). Every block describes its own figures in its folder
// (models/<block>/<block>_figures.cpp), the SoC the ones of the whole run (sc_main/
// soc_figures.cpp). `binofeat-sim --list-stats` prints the registry, every run writes it beside
// stats.json as stats_schema.json, and docs/reading_results.md lists it; a test checks that
// every figure a run writes is described.
#pragma once

#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

namespace binofeat::model {

// One figure. `path` is its place in stats.json: the keys from the top joined by '.', where
// `<name>` stands for any key of a kind (a block, a buffer, a port: `stages.<block>.busy_cycles`)
// and `[]` for every element of an array (`frames[].done_cycle`). `unit` is empty for a name, a
// flag or a text. `block` is the block (or "soc") that measures it.
struct Figure {
    std::string path;
    std::string unit;
    std::string description;
    std::string block;
};

class FigureRegistry {
  public:
    // A figure; a path already described is a programming error (std::logic_error).
    void add(const std::string& path, const std::string& unit, const std::string& description,
             const std::string& block);
    // A distribution (models/common/performance.hpp) at `path`: samples, min, mean, stdev, p50,
    // p95, p99, max in `unit`, and its histogram {edges, counts}.
    void add_distribution(const std::string& path, const std::string& unit,
                          const std::string& description, const std::string& block);

    // A buffer's fill level at `path` (models/common/stats.hpp, Stats::Level): capacity, max and
    // time-weighted mean, in `unit`.
    void add_buffer(const std::string& path, const std::string& unit,
                    const std::string& description, const std::string& block);

    const std::vector<Figure>& figures() const { return figures_; }
    // The figure that describes the concrete path `path` (e.g. "stages.rectifier.busy_cycles"),
    // the first added whose pattern matches; nullptr if none does.
    const Figure* find(const std::string& path) const;
    // Every value of `stats` (its leaves: numbers, strings, flags, nulls, and empty arrays and
    // objects, as `path[]` and `path{}`) that no figure describes, as concrete paths. `skip` names
    // top-level keys not to look into (stats.json's "config" holds parameters, described by
    // --list-params).
    std::vector<std::string> undescribed(const nlohmann::json& stats,
                                         const std::vector<std::string>& skip = {}) const;

    // One line per figure: path, unit, block, description (--list-stats).
    std::string describe() const;
    // {"figures": [{"path", "unit", "description", "block"}, ...]} (stats_schema.json).
    nlohmann::ordered_json schema() const;

  private:
    std::vector<Figure> figures_;
    std::vector<std::regex> patterns_;  // figures_[i]'s path as an expression
};

}  // namespace binofeat::model
