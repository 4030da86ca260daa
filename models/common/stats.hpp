// Counters and per-frame records that the blocks fill in as the simulation runs, and the JSON
// report sc_main writes from them. Times are kept in picoseconds and reported in PL cycles.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <systemc>
#include <vector>

namespace binofeat::model {

class Stats {
  public:
    explicit Stats(sc_core::sc_time pl_period = sc_core::sc_time(10, sc_core::SC_NS))
        : pl_ps_(pl_period.value()) {}

    // A stage's work on a processed frame spans [start, end); several calls widen the span.
    void stage(const std::string& name, int frame, const sc_core::sc_time& start,
               const sc_core::sc_time& end);
    // Time a stage was busy (adds to its busy_cycles).
    void busy(const std::string& name, const sc_core::sc_time& duration);
    // A buffer's fill level changes to `level` at `t` (times must not decrease per buffer).
    void level(const std::string& name, std::uint64_t capacity, std::uint64_t level,
               const sc_core::sc_time& t);
    void count(const std::string& name, std::uint64_t n = 1) { counters_[name] += n; }
    std::uint64_t counter(const std::string& name) const;

    // Per processed frame: the first pixel leaving the cameras, the last byte leaving Ethernet.
    void frame_source(int frame, int camera_frame, const sc_core::sc_time& first_pixel);
    void frame_done(int frame, const sc_core::sc_time& last_byte);
    void frame_value(int frame, const std::string& name, std::uint64_t v);
    int frames_done() const { return frames_done_; }
    // From the first stage start of frame `first` to the last stage end of frame `last`; false
    // if those frames were not reached.
    bool frame_span(int first, int last, sc_core::sc_time& start, sc_core::sc_time& end) const;
    // DDR traffic per time bin, for the bandwidth-over-time picture.
    void ddr_bytes(const sc_core::sc_time& t, std::uint64_t bytes);

    struct Summary {
        double fps = 0;
        double frame_period_cycles = 0;
        double latency_min = 0, latency_mean = 0, latency_max = 0;
    };
    Summary summary(double pl_mhz) const;

    // The "stats" object of stats.json, without the configuration and simulator-speed parts.
    std::string json(double pl_mhz, const sc_core::sc_time& end, int indent) const;
    std::uint64_t cycles(const sc_core::sc_time& t) const {
        return (t.value() + pl_ps_ - 1) / pl_ps_;
    }

    static constexpr std::uint64_t kDdrBinCycles = 10000;

  private:
    struct Span {
        std::uint64_t start_ps = ~std::uint64_t{0}, end_ps = 0;
    };
    struct Buffer {
        std::uint64_t capacity = 0, max = 0, last = 0, last_ps = 0;
        long double weighted = 0;  // level * ps
    };
    struct Frame {
        int camera_frame = -1;
        std::uint64_t first_pixel_ps = 0, done_ps = 0;
        bool done = false;
        std::map<std::string, Span> stages;
        std::map<std::string, std::uint64_t> values;
    };
    Frame& frame(int f);

    std::uint64_t pl_ps_;
    std::map<std::string, std::uint64_t> busy_ps_;
    std::map<std::string, Buffer> buffers_;
    std::map<std::string, std::uint64_t> counters_;
    std::vector<Frame> frames_;
    std::vector<std::uint64_t> ddr_bins_;
    int frames_done_ = 0;
};

}  // namespace binofeat::model
