// The figures of a run, computed from what the blocks recorded in Stats: the steady-state frame
// rate, each stage's rate and utilisation, the bottleneck, whether the run reached a steady
// state, and latency distributions. docs/timing.md ("The figures") states every rule used here.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "stats.hpp"

namespace binofeat::model {

struct StageFigures {
    std::string name;
    double utilisation = 0;         // busy share of the measurement window
    double rate_fps = -1;           // frames leaving the stage in the window (-1: not a stage)
    double capacity_fps = -1;       // rate / utilisation: what the stage alone could sustain
    std::uint64_t busy_cycles = 0;  // whole run
    std::string busiest_part;       // the part whose share is the utilisation ("": the block)
};

struct Performance {
    double fps = 0;                  // steady-state rate, measured at the bottleneck
    double frame_period_cycles = 0;  // PL cycles per frame at that rate
    double exit_fps = 0;             // frames whose last result byte left the MAC, per second
    std::string bottleneck;          // the block that sets the rate ("" if too few frames)
    std::string measured_at;         // the stage whose departures give fps
    bool steady_state = false;
    std::vector<std::string> not_steady;      // why not, one line each
    int window_first = -1, window_last = -1;  // processed frames of the measurement window
    std::uint64_t window_start_ps = 0, window_end_ps = 0;
    std::vector<StageFigures> stages;  // pipeline order
};

// `blocks` in pipeline order.
Performance analyse(const Stats& stats, double pl_mhz, const std::vector<std::string>& blocks);

// The "stats" part of stats.json: the figures, per-stage details, buffers, counters, the
// feature totals.
nlohmann::ordered_json stats_json(const Stats& stats, const Performance& perf,
                                  const sc_core::sc_time& end);
// Frame k's record in stats.json "frames".
nlohmann::ordered_json frame_json(const Stats& stats, std::size_t k);
// The long parts of stats.json, written record by record rather than built as one JSON value:
// `"frames": [...], "ddr_timeline": {...}` (no leading or trailing comma).
void write_frames_json(std::ostream& out, const Stats& stats);

}  // namespace binofeat::model
