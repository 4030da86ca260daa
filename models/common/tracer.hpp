// Value-change recorder for GTKWave. Blocks register probes (name, width) under their own scope
// and record changes with the exact time they happen, which may be ahead of the simulation time
// (a change a block has already scheduled). The file is written at the end, sorted by time,
// restricted to a time window and to the selected blocks. A probe of a block that is filtered
// out costs one branch per change.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <systemc>
#include <vector>

namespace binofeat::model {

class Tracer;

class Probe {
  public:
    Probe() = default;
    // Records `value` from time `t` on (default: now).
    void set(std::uint64_t value, const sc_core::sc_time& t = sc_core::sc_time_stamp());
    explicit operator bool() const { return tracer_ != nullptr; }

  private:
    friend class Tracer;
    Tracer* tracer_ = nullptr;
    int id_ = -1;
};

class Tracer {
  public:
    struct Window {
        sc_core::sc_time start = sc_core::SC_ZERO_TIME;
        sc_core::sc_time end = sc_core::sc_max_time();
    };
    // `blocks` empty selects every block.
    void enable(std::vector<std::string> blocks, Window window);
    // Narrows the window after the run (e.g. to the span of some frames).
    void set_window(Window window) { window_ = window; }
    bool enabled() const { return enabled_; }
    Probe probe(const std::string& block, const std::string& name, int width);
    // After elaboration: "" if every name given to enable() names a block that has probes;
    // otherwise a line naming the unknown ones and listing the blocks.
    std::string unknown_blocks() const;
    // Writes the VCD to `path` (via a temporary file); returns the number of changes written.
    std::size_t write(const std::string& path) const;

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
    void record(int id, std::uint64_t value, const sc_core::sc_time& t);
    bool selected(const std::string& block) const;

    bool enabled_ = false;
    std::vector<std::string> blocks_;
    std::set<std::string> seen_;  // every block that asked for a probe
    Window window_;
    std::vector<Signal> signals_;
    std::vector<Change> changes_;
};

}  // namespace binofeat::model
