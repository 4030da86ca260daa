// Value-change recorder for GTKWave. Blocks register probes (name, width) under their own scope
// and record changes with the exact time they happen, which may be ahead of the simulation time
// (a change a block has already scheduled) or somewhat behind it (an interval a block records
// when its work has ended). The VCD is written while the simulation runs: a change is kept only
// if its block is selected and it can fall inside the time window, and the changes are written
// in time order once the simulation is far enough past them (advance()), so a trace costs the
// memory of its recent past, not of the run. docs/tracing.md describes the window rules.
#pragma once

#include <cstdint>
#include <fstream>
#include <set>
#include <string>
#include <systemc>
#include <vector>

namespace binofeat::model {

class Tracer;

// The width of a probe of an image's line number 0..height-1: 11 bits (the width of the first
// designs' traces, kept so that their VCDs stay as they were), more for an image over 2048 lines.
inline int line_probe_bits(int height) {
    int bits = 11;
    while ((1 << bits) < height) ++bits;
    return bits;
}

class Probe {
  public:
    Probe() = default;
    // Records `value` from time `t` on (default: now). Inline: a probe of a run without a
    // trace costs a test.
    void set(std::uint64_t value) {
        if (tracer_ != nullptr) set(value, sc_core::sc_time_stamp());
    }
    void set(std::uint64_t value, const sc_core::sc_time& t);
    explicit operator bool() const { return tracer_ != nullptr; }

  private:
    friend class Tracer;
    Tracer* tracer_ = nullptr;
    int id_ = -1;
};

class Tracer {
  public:
    static constexpr std::uint64_t kNever = ~std::uint64_t{0};
    struct Window {
        sc_core::sc_time start = sc_core::SC_ZERO_TIME;
        sc_core::sc_time end = sc_core::sc_max_time();
    };
    // `blocks` empty selects every block.
    void enable(std::vector<std::string> blocks, Window window);
    // The window is the span of processed frames first..last (--vcd-frames), found while they
    // run: see window_floor(), window_start() and window_end().
    void enable_frames(std::vector<std::string> blocks, int first, int last);
    bool enabled() const { return enabled_; }
    bool frame_window() const { return first_frame_ >= 0; }
    int first_frame() const { return first_frame_; }
    int last_frame() const { return last_frame_; }
    Probe probe(const std::string& block, const std::string& name, int width);
    // After elaboration: "" if every name given to enable() names a block that has probes;
    // otherwise a line naming the unknown ones and listing the blocks.
    std::string unknown_blocks() const;

    // After elaboration (every probe exists): the VCD goes to `path` from now on. Messages name
    // it `shown` (its place once the output folder is committed) if given.
    void open(const std::string& path, const std::string& shown = "");
    // No change recorded from now on will be earlier than `horizon_ps`: every change before it
    // is written (or folded into the window's initial values).
    void advance(std::uint64_t horizon_ps);
    // A frame window's progress: its start cannot be before `floor_ps`; it starts at
    // `start_ps`; it ends at `end_ps` (inclusive).
    void window_floor(std::uint64_t floor_ps);
    void window_start(std::uint64_t start_ps);
    void window_end(std::uint64_t end_ps);
    bool window_started() const { return lo_ != kNever; }
    bool window_ended() const { return hi_ != kNever; }
    // Writes what is left and closes the file; false if a frame window never started (the
    // file then holds no trace and the caller reports the error).
    bool finish();

    struct Figures {
        std::uint64_t start_ps = 0, end_ps = kNever;
        std::size_t changes_written = 0;
        std::size_t late_changes = 0;  // arrived after their time had been written (a model bug)
        std::size_t peak_buffered = 0;
    };
    const Figures& figures() const { return figures_; }

  private:
    friend class Probe;
    struct Signal {
        std::string block, name;
        int width;
    };
    struct Change {
        std::uint64_t time_ps;
        int id;
        std::uint64_t value;
    };
    struct Initial {  // a signal's value at the window's start: its latest change before it
        std::uint64_t time_ps = 0;
        std::uint64_t value = 0;
    };
    void enable_blocks(std::vector<std::string> blocks);
    void record(int id, std::uint64_t value, const sc_core::sc_time& t);
    bool selected(const std::string& block) const;
    void fold(const Change& c);
    void fold_below(std::uint64_t t);
    void write_header();
    void write_change(const Change& c);

    bool enabled_ = false;
    std::vector<std::string> blocks_;
    std::set<std::string> seen_;  // every block that asked for a probe
    int first_frame_ = -1, last_frame_ = -1;
    std::vector<Signal> signals_;

    // The window [lo_, hi_] (kNever: not known yet) and what is known before it starts.
    std::uint64_t floor_ = 0, lo_ = 0, hi_ = kNever;
    std::uint64_t folded_ = 0;  // pending_ holds no change below this
    std::vector<Initial> initial_;
    std::vector<Change> pending_;   // recorded, not yet written: at or after floor_/lo_
    std::uint64_t written_to_ = 0;  // every change before this time has been written
    bool dumped_ = false;           // $dumpvars written
    std::vector<std::uint64_t> current_;
    std::uint64_t last_time_ = kNever;
    std::string path_, tmp_;
    std::ofstream out_;
    Figures figures_;
};

inline void Probe::set(std::uint64_t value, const sc_core::sc_time& t) {
    if (tracer_ != nullptr) tracer_->record(id_, value, t);
}

}  // namespace binofeat::model
