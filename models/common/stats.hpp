// Counters and per-frame records that the blocks fill in as the simulation runs. Times are kept
// in picoseconds and reported in PL cycles; models/common/performance.hpp turns them into the
// figures of stats.json (fps, bottleneck, steady state, latency distributions).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <systemc>
#include <vector>

#include "clock.hpp"
#include "tracer.hpp"

namespace binofeat::model {

// The cycles a block was doing work, as a union of [start, end) intervals: overlapping or
// touching intervals (two images in the extractor's pipeline, back-to-back bursts) count once.
// The block's VCD `busy` signal is driven from the same union, so the trace and the counter
// agree by construction. Intervals may arrive out of order: one that starts before the open
// interval extends it, or stands on its own, as far as it is not before the end of the last
// closed interval (what precedes that is clamped: intervals arrive at most one open interval
// late).
class Activity {
  public:
    Activity() = default;
    Activity(Probe busy, std::uint64_t* last_activity_ps)
        : probe_(busy), last_activity_ps_(last_activity_ps) {}
    void add(const sc_core::sc_time& start, const sc_core::sc_time& end) {
        add(start.value(), end.value());
    }
    void add(std::uint64_t start_ps, std::uint64_t end_ps);
    // Busy picoseconds before `t_ps` (the intervals recorded so far, the open one clipped).
    std::uint64_t busy_ps(std::uint64_t t_ps) const;
    std::uint64_t total_ps() const { return closed_ps_ + (open_ ? end_ - start_ : 0); }
    // Closes the open interval (its falling edge goes to the VCD), at the end of the run.
    void flush();
    // Closes the open interval if it ended before `t_ps`: no interval will arrive that touches
    // it (the tracer's horizon, Soc::advance_trace).
    void close_before(std::uint64_t t_ps);

  private:
    void edge(std::uint64_t value, std::uint64_t ps) {
        if (probe_) probe_.set(value, ps_time(ps));
    }
    Probe probe_;
    std::uint64_t* last_activity_ps_ = nullptr;
    std::uint64_t closed_ps_ = 0, closed_end_ = 0, start_ = 0, end_ = 0;
    bool open_ = false;
};

class Stats {
  public:
    explicit Stats(sc_core::sc_time pl_period = sc_core::sc_time(10, sc_core::SC_NS))
        : pl_ps_(pl_period.value()) {}
    Stats(const Stats&) = delete;
    Stats& operator=(const Stats&) = delete;

    // A block's busy time; `busy` is its VCD signal (may be disabled). The reference stays valid.
    Activity& activity(const std::string& block, Probe busy = {});
    // Marks an activity as a part of `block` (a port of the memory path, a block's read
    // engine): a block is as busy as its busiest part when the bottleneck is sought.
    void part_of(const std::string& activity, const std::string& block) {
        parts_[block].push_back(activity);
    }
    std::vector<std::string> parts(const std::string& block) const {
        const auto it = parts_.find(block);
        return it == parts_.end() ? std::vector<std::string>{} : it->second;
    }
    // Time `block` spent blocked on a full `queue` (its output could not go on).
    void stall(const std::string& block, const std::string& queue, const sc_core::sc_time& d);
    // A stage's work on a processed frame spans [start, end); several calls widen the span.
    // `image` 0/1 also records the left/right image's own span (rectifier, extractor).
    void stage(const std::string& block, int frame, const sc_core::sc_time& start,
               const sc_core::sc_time& end, int image = -1);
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
    void ddr_bytes(std::uint64_t t_ps, std::uint64_t bytes);  // t_ps: the time's value
    // The last time any block recorded activity (for the watchdog).
    std::uint64_t last_activity_ps() const { return last_activity_ps_; }
    // Frames lost (a capture overflow) since a frame last completed a stage.
    int lost_since_progress() const { return lost_since_progress_; }
    void frame_lost() {
        ++lost_since_progress_;
        progress.notify(sc_core::SC_ZERO_TIME);
    }
    // Notified when a frame finishes or is lost.
    sc_core::sc_event progress;
    // Writes every block's open busy interval to the VCD.
    void flush();
    // Closes the busy intervals that ended before `t_ps`.
    void close_before(std::uint64_t t_ps);

    std::uint64_t cycles(const sc_core::sc_time& t) const { return cycles(t.value()); }
    std::uint64_t cycles(std::uint64_t ps) const { return (ps + pl_ps_ - 1) / pl_ps_; }
    std::uint64_t pl_ps() const { return pl_ps_; }

    static constexpr std::uint64_t kDdrBinCycles = 10000;

    struct Span {
        std::uint64_t start_ps = ~std::uint64_t{0}, end_ps = 0;
        bool reached() const { return start_ps != ~std::uint64_t{0}; }
    };
    struct Buffer {
        std::uint64_t capacity = 0, max = 0, last = 0, last_ps = 0;
        long double weighted = 0;  // level * ps
    };
    // A buffer's fill level, as its block reports each change (times must not decrease per
    // buffer). The name is looked up once, at the first report: a buffer never reported is not
    // listed.
    class Level {
      public:
        Level() = default;
        Level(Stats& stats, std::string name) : stats_(&stats), name_(std::move(name)) {}
        void set(std::uint64_t capacity, std::uint64_t level, const sc_core::sc_time& t) {
            if (buffer_ == nullptr) buffer_ = &stats_->buffers_[name_];
            record(*buffer_, capacity, level, t);
        }

      private:
        Stats* stats_ = nullptr;
        std::string name_;
        Buffer* buffer_ = nullptr;  // std::map keeps its elements where they are
    };
    static constexpr std::uint64_t kNoValue = ~std::uint64_t{0};
    // One processed frame, held for the whole run (the figures are over all frames), so it is
    // kept small: stages, values and busy times are indexed by the ids of stage_names(),
    // value_names() and activity_names(); an index past a vector's end was not recorded.
    struct Frame {
        struct Stage {
            Span all, image[2];  // the stage's span, and the left / right image's own
        };
        int camera_frame = -1;
        std::uint64_t first_pixel_ps = 0, done_ps = 0;
        bool done = false;
        std::vector<Stage> stages;
        std::vector<std::uint64_t> values;        // kNoValue where not recorded
        std::vector<std::uint64_t> busy_at_done;  // every activity's busy ps at done_ps
    };
    // The span of stage `name` in frame `f` (image 0/1: that image's), or nullptr.
    const Span* stage_span(const Frame& f, const std::string& name, int image = -1) const;
    // Activity `name`'s busy ps when frame `f` was done, or kNoValue.
    std::uint64_t busy_at_done(const Frame& f, const std::string& name) const;
    // Names and ids, in name order (as stats.json lists them).
    std::vector<std::pair<std::string, int>> stage_names() const { return sorted(stage_ids_); }
    std::vector<std::pair<std::string, int>> value_names() const { return sorted(value_ids_); }
    const std::vector<Frame>& frames() const { return frames_; }
    const std::map<std::string, Activity>& activities() const { return activities_; }
    const std::map<std::string, std::map<std::string, std::uint64_t>>& stalls() const {
        return stall_ps_;
    }
    const std::map<std::string, Buffer>& buffers() const { return buffers_; }
    const std::map<std::string, std::uint64_t>& counters() const { return counters_; }
    const std::vector<std::uint64_t>& ddr_bins() const { return ddr_bins_; }

  private:
    static void record(Buffer& b, std::uint64_t capacity, std::uint64_t level,
                       const sc_core::sc_time& t);
    Frame& frame(int f);
    static int id(std::map<std::string, int>& ids, const std::string& name);
    static std::vector<std::pair<std::string, int>> sorted(const std::map<std::string, int>& ids) {
        return {ids.begin(), ids.end()};
    }
    std::map<std::string, int> stage_ids_, value_ids_, activity_ids_;
    std::vector<const Activity*> activity_order_;  // by activity id

    std::uint64_t pl_ps_;
    std::map<std::string, Activity> activities_;
    std::map<std::string, std::vector<std::string>> parts_;
    std::map<std::string, std::map<std::string, std::uint64_t>> stall_ps_;
    std::map<std::string, Buffer> buffers_;
    std::map<std::string, std::uint64_t> counters_;
    std::vector<Frame> frames_;
    std::vector<std::uint64_t> ddr_bins_;
    int frames_done_ = 0;
    std::uint64_t last_activity_ps_ = 0;
    int lost_since_progress_ = 0;
};

}  // namespace binofeat::model
