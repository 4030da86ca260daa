#include "performance.hpp"

#include <algorithm>
#include <boost/accumulators/accumulators.hpp>
#include <boost/accumulators/statistics/max.hpp>
#include <boost/accumulators/statistics/mean.hpp>
#include <boost/accumulators/statistics/min.hpp>
#include <boost/accumulators/statistics/stats.hpp>
#include <boost/accumulators/statistics/variance.hpp>
#include <boost/histogram.hpp>
#include <cmath>

namespace binofeat::model {
namespace {

namespace acc = boost::accumulators;

// Two utilisations closer than this are a tie, decided by the pipeline rank below.
constexpr double kTie = 0.01;
// Below this, no block is saturated: the rate is set by when frames arrive.
constexpr double kSaturated = 0.9;
// Steady state: the window needs this many frames, rates this close, latency this flat.
constexpr int kSteadyFrames = 4;
constexpr double kRateTolerance = 0.01;
constexpr double kLatencyTolerance = 0.02;

// On a tie the block further down the pipeline is named (it is the one being fed at its own
// pace); the DDR, which every block waits on when it is saturated, ranks above all.
int rank(const std::string& block) {
    static const char* order[] = {
        "camera", "capture",  "rectifier", "feature_extractor", "match_executor", "dma",
        "arm",    "ethernet", "ddr"};
    for (int i = 0; i < 9; ++i)
        if (block.rfind(order[i], 0) == 0) return i;
    return -1;
}

// The per-frame stage whose departures measure the rate a block sets.
std::string measuring_stage(const std::string& bottleneck) {
    if (bottleneck.rfind("camera_", 0) == 0) return "capture_" + bottleneck.substr(7);
    if (bottleneck == "ddr" || bottleneck == "frame_buffers") return "ethernet";
    return bottleneck;
}

// Frames per second from departures d (ps, increasing) of consecutive frames.
double rate(const std::vector<std::uint64_t>& d, double pl_mhz, std::uint64_t pl_ps) {
    if (d.size() < 2 || d.back() <= d.front()) return 0;
    const double period_cycles =
        static_cast<double>(d.back() - d.front()) / pl_ps / static_cast<double>(d.size() - 1);
    return pl_mhz * 1e6 / period_cycles;
}

// Nearest-rank percentile of sorted samples.
double percentile(const std::vector<double>& sorted, double p) {
    if (sorted.empty()) return 0;
    const auto k = static_cast<std::size_t>(std::ceil(p / 100.0 * sorted.size()));
    return sorted[std::min(sorted.size() - 1, k == 0 ? 0 : k - 1)];
}

// min, mean, stdev, p50/p95/p99, max and a 16-bin histogram of samples (cycles).
nlohmann::ordered_json distribution(std::vector<double> v) {
    nlohmann::ordered_json j;
    j["samples"] = v.size();
    if (v.empty()) return j;
    std::sort(v.begin(), v.end());
    acc::accumulator_set<
        double, acc::stats<acc::tag::min, acc::tag::max, acc::tag::mean, acc::tag::variance>>
        a;
    for (double x : v) a(x);
    j["min"] = acc::min(a);
    j["mean"] = acc::mean(a);
    j["stdev"] = std::sqrt(acc::variance(a));
    j["p50"] = percentile(v, 50);
    j["p95"] = percentile(v, 95);
    j["p99"] = percentile(v, 99);
    j["max"] = acc::max(a);
    const double lo = v.front(), hi = v.back() > v.front() ? v.back() : v.front() + 1;
    auto h = boost::histogram::make_histogram(
        boost::histogram::axis::regular<>(16, lo, std::nextafter(hi, hi * 2 + 1)));
    for (double x : v) h(x);
    std::vector<double> edges;
    std::vector<std::uint64_t> counts;
    for (auto&& bin : boost::histogram::indexed(h)) {
        edges.push_back(bin.bin().lower());
        counts.push_back(static_cast<std::uint64_t>(*bin));
    }
    edges.push_back(hi);
    j["histogram"] = {{"edges", edges}, {"counts", counts}};
    return j;
}

nlohmann::ordered_json span_json(const Stats& s, const Stats::Span& sp) {
    return {{"start", s.cycles(sp.start_ps)}, {"end", s.cycles(sp.end_ps)}};
}

}  // namespace

Performance analyse(const Stats& stats, double pl_mhz, const std::vector<std::string>& blocks) {
    Performance p;
    const auto& frames = stats.frames();
    std::vector<int> done;
    for (std::size_t i = 0; i < frames.size(); ++i)
        if (frames[i].done) done.push_back(static_cast<int>(i));
    const int n = static_cast<int>(done.size());
    if (n < 2) {
        p.not_steady.push_back("fewer than two frames left the SoC");
        for (const std::string& b : blocks) {
            StageFigures f;
            f.name = b;
            p.stages.push_back(f);
        }
        return p;
    }
    // The measurement window: the second half of the finished frames, frame 0 (no trace
    // matching, empty pipeline) always excluded when there are three or more.
    const int w0 = n >= 3 ? std::max(1, n / 2) : 0;
    p.window_first = done[static_cast<std::size_t>(w0)];
    p.window_last = done.back();
    const Stats::Frame& first = frames[static_cast<std::size_t>(p.window_first)];
    const Stats::Frame& last = frames[static_cast<std::size_t>(p.window_last)];
    p.window_start_ps = first.done_ps;
    p.window_end_ps = last.done_ps;
    const double window_ps = static_cast<double>(last.done_ps - first.done_ps);

    auto departures = [&](const std::string& stage, int from, int to) {
        std::vector<std::uint64_t> d;
        for (int i = from; i <= to; ++i) {
            const auto& st = frames[static_cast<std::size_t>(done[static_cast<std::size_t>(i)])];
            if (const Stats::Span* sp = stats.stage_span(st, stage)) d.push_back(sp->end_ps);
        }
        return d;
    };
    std::vector<std::uint64_t> exits;
    for (int i = w0; i < n; ++i) exits.push_back(frames[static_cast<std::size_t>(done[i])].done_ps);
    p.exit_fps = rate(exits, pl_mhz, stats.pl_ps());

    double best = -1;
    for (const std::string& b : blocks) {
        StageFigures f;
        f.name = b;
        const auto a = stats.activities().find(b);
        auto window_share = [&](const std::string& activity) {
            const std::uint64_t lo = stats.busy_at_done(first, activity),
                                hi = stats.busy_at_done(last, activity);
            if (lo == Stats::kNoValue || hi == Stats::kNoValue || window_ps <= 0) return 0.0;
            return static_cast<double>(hi - lo) / window_ps;
        };
        if (a != stats.activities().end()) {
            f.busy_cycles = stats.cycles(a->second.total_ps());
            f.utilisation = window_share(b);
            // A block is as busy as its busiest part (an HP port's channel, say).
            for (const std::string& part : stats.parts(b)) {
                const double u = window_share(part);
                if (u > f.utilisation) {
                    f.utilisation = u;
                    f.busiest_part = part;
                }
            }
        }
        const std::vector<std::uint64_t> d = departures(b, w0, n - 1);
        if (d.size() >= 2) {
            f.rate_fps = rate(d, pl_mhz, stats.pl_ps());
            if (f.utilisation > 0) f.capacity_fps = f.rate_fps / f.utilisation;
        }
        const bool wins = f.utilisation > best + kTie ||
                          (f.utilisation > best - kTie && rank(b) > rank(p.bottleneck));
        if (a != stats.activities().end() && wins) {
            best = std::max(best, f.utilisation);
            p.bottleneck = b;
        }
        p.stages.push_back(f);
    }
    // No block saturated: frames reach the pipeline more slowly than it could take them, paced
    // by when a bank is free and the cameras deliver into it (free-running sensors aliased by
    // the banks, or a trigger round trip longer than the processing of the frames in hand).
    if (best < kSaturated) p.bottleneck = "frame_buffers";
    p.measured_at = measuring_stage(p.bottleneck);
    const std::vector<std::uint64_t> d = departures(p.measured_at, w0, n - 1);
    p.fps = d.size() >= 2 ? rate(d, pl_mhz, stats.pl_ps()) : p.exit_fps;
    if (p.fps <= 0) {
        p.measured_at = "ethernet";
        p.fps = p.exit_fps;
    }
    p.frame_period_cycles = p.fps > 0 ? pl_mhz * 1e6 / p.fps : 0;

    // Steady state: enough frames, the rate converged, latency not rising, exits keeping up.
    const int wn = n - w0;
    if (wn < kSteadyFrames) {
        p.not_steady.push_back("run too short: " + std::to_string(wn) +
                               " frames in the measurement window, " +
                               std::to_string(kSteadyFrames) + " needed (use more --frames)");
    } else {
        const int mid = w0 + wn / 2;
        const std::vector<std::uint64_t> a = departures(p.measured_at, w0, mid),
                                         b = departures(p.measured_at, mid, n - 1);
        const double ra = rate(a, pl_mhz, stats.pl_ps()), rb = rate(b, pl_mhz, stats.pl_ps());
        if (ra > 0 && rb > 0 && std::fabs(ra - rb) > kRateTolerance * std::max(ra, rb)) {
            p.not_steady.push_back("rate not converged: " + std::to_string(ra) + " then " +
                                   std::to_string(rb) + " fps");
        }
        double la = 0, lb = 0;
        for (int i = w0; i < n; ++i) {
            const auto& f = frames[static_cast<std::size_t>(done[static_cast<std::size_t>(i)])];
            (i < mid ? la : lb) += static_cast<double>(f.done_ps - f.first_pixel_ps);
        }
        la /= mid - w0;
        lb /= n - mid;
        if (lb - la > kLatencyTolerance * la) {
            p.not_steady.push_back("latency still rising: mean " +
                                   std::to_string(stats.cycles(static_cast<std::uint64_t>(la))) +
                                   " then " +
                                   std::to_string(stats.cycles(static_cast<std::uint64_t>(lb))) +
                                   " cycles (queues are filling)");
        }
    }
    if (p.exit_fps > 0 && std::fabs(p.exit_fps - p.fps) > kRateTolerance * p.fps) {
        p.not_steady.push_back("results leave at " + std::to_string(p.exit_fps) +
                               " fps over the window, the bottleneck passes " +
                               std::to_string(p.fps) + " fps");
    }
    p.steady_state = p.not_steady.empty();
    return p;
}

nlohmann::ordered_json stats_json(const Stats& stats, const Performance& p,
                                  const sc_core::sc_time& end) {
    using J = nlohmann::ordered_json;
    const std::uint64_t end_cycles = stats.cycles(end);
    J j;
    j["fps"] = p.fps;
    j["frame_period_cycles"] = p.frame_period_cycles;
    j["exit_fps"] = p.exit_fps;
    j["bottleneck"] = p.bottleneck.empty() ? J() : J(p.bottleneck);
    j["measured_at"] = p.measured_at.empty() ? J() : J(p.measured_at);
    j["steady_state"] = p.steady_state;
    j["not_steady_because"] = p.not_steady;
    j["window"] = {{"first_frame", p.window_first},
                   {"last_frame", p.window_last},
                   {"start_cycle", stats.cycles(p.window_start_ps)},
                   {"end_cycle", stats.cycles(p.window_end_ps)}};
    std::vector<double> latency;
    std::map<std::string, std::vector<double>> durations;
    const auto stage_names = stats.stage_names();
    for (const auto& f : stats.frames()) {
        if (f.done)
            latency.push_back(static_cast<double>(f.done_ps - f.first_pixel_ps) /
                              static_cast<double>(stats.pl_ps()));
        for (const auto& [name, id] : stage_names) {
            if (static_cast<std::size_t>(id) >= f.stages.size()) continue;
            const Stats::Span& sp = f.stages[static_cast<std::size_t>(id)].all;
            if (sp.end_ps >= sp.start_ps && sp.reached())
                durations[name].push_back(static_cast<double>(stats.cycles(sp.end_ps)) -
                                          static_cast<double>(stats.cycles(sp.start_ps)));
        }
    }
    j["latency_cycles"] = distribution(latency);
    j["simulated_cycles"] = end_cycles;
    J stages = J::object();
    for (const StageFigures& f : p.stages) {
        J s;
        s["busy_cycles"] = f.busy_cycles;
        s["utilisation"] = end_cycles ? static_cast<double>(f.busy_cycles) / end_cycles : 0.0;
        s["window_utilisation"] = f.utilisation;
        if (!f.busiest_part.empty()) s["busiest_part"] = f.busiest_part;
        s["rate_fps"] = f.rate_fps >= 0 ? J(f.rate_fps) : J();
        s["capacity_fps"] = f.capacity_fps >= 0 ? J(f.capacity_fps) : J();
        J stalls = J::object();
        const auto it = stats.stalls().find(f.name);
        if (it != stats.stalls().end())
            for (const auto& [queue, ps] : it->second) stalls[queue] = stats.cycles(ps);
        s["stalled_cycles"] = stalls;
        const auto dur = durations.find(f.name);
        if (dur != durations.end()) s["duration_cycles"] = distribution(dur->second);
        stages[f.name] = s;
    }
    // Activities that are not pipeline blocks (e.g. the rectifier's read engine).
    const std::vector<std::string> ports = stats.parts("ddr");  // in the ddr section
    for (const auto& [name, a] : stats.activities()) {
        if (stages.contains(name) || std::count(ports.begin(), ports.end(), name)) continue;
        const std::uint64_t busy = stats.cycles(a.total_ps());
        stages[name] = {{"busy_cycles", busy},
                        {"utilisation", end_cycles ? static_cast<double>(busy) / end_cycles : 0.0}};
    }
    j["stages"] = stages;
    J buffers = J::object();
    for (const auto& [name, b] : stats.buffers()) {
        long double weighted = b.weighted;
        if (end.value() > b.last_ps)
            weighted += static_cast<long double>(b.last) * (end.value() - b.last_ps);
        buffers[name] = {{"capacity", b.capacity},
                         {"max", b.max},
                         {"mean", end.value() ? static_cast<double>(weighted / end.value()) : 0.0}};
    }
    j["buffers"] = buffers;
    j["counters"] = stats.counters();
    // The features over the run (the per-frame records hold them frame by frame).
    std::uint64_t features[2] = {0, 0}, dropped = 0;
    for (const auto& [name, id] : stats.value_names()) {
        const int side = name == "features_L" ? 0 : name == "features_R" ? 1 : -1;
        const bool drop = name == "dropped_L" || name == "dropped_R";
        if (side < 0 && !drop) continue;
        for (const auto& f : stats.frames()) {
            if (static_cast<std::size_t>(id) >= f.values.size()) continue;
            const std::uint64_t v = f.values[static_cast<std::size_t>(id)];
            if (v == Stats::kNoValue) continue;
            (drop ? dropped : features[side]) += v;
        }
    }
    j["features"] = {{"left", features[0]}, {"right", features[1]}, {"dropped", dropped}};
    return j;
}

nlohmann::ordered_json frame_json(const Stats& stats, std::size_t k) {
    using J = nlohmann::ordered_json;
    const Stats::Frame& f = stats.frames()[k];
    J o;
    o["frame"] = k;
    o["camera_frame"] = f.camera_frame;
    o["first_pixel_cycle"] = stats.cycles(f.first_pixel_ps);
    o["done"] = f.done;
    o["done_cycle"] = f.done ? J(stats.cycles(f.done_ps)) : J();
    o["latency_cycles"] = f.done ? J(static_cast<double>(f.done_ps - f.first_pixel_ps) /
                                     static_cast<double>(stats.pl_ps()))
                                 : J();
    for (const auto& [name, id] : stats.value_names()) {
        if (static_cast<std::size_t>(id) < f.values.size() &&
            f.values[static_cast<std::size_t>(id)] != Stats::kNoValue)
            o[name] = f.values[static_cast<std::size_t>(id)];
    }
    J st = J::object();
    for (const auto& [name, id] : stats.stage_names()) {
        const Stats::Span* sp = stats.stage_span(f, name);
        if (sp == nullptr) continue;
        J s = span_json(stats, *sp);
        for (int side = 0; side < 2; ++side)
            if (const Stats::Span* im = stats.stage_span(f, name, side))
                s[side ? "R" : "L"] = span_json(stats, *im);
        st[name] = s;
    }
    o["stages"] = st;
    return o;
}

void write_frames_json(std::ostream& out, const Stats& stats) {
    out << "\"frames\": [";
    for (std::size_t k = 0; k < stats.frames().size(); ++k) {
        std::string item = frame_json(stats, k).dump(2);
        // Indented as an element of a top-level array.
        for (std::size_t at = item.find('\n'); at != std::string::npos;
             at = item.find('\n', at + 1))
            item.insert(at + 1, "    ");
        out << (k ? ",\n    " : "\n    ") << item;
    }
    out << (stats.frames().empty() ? "]" : "\n  ]");
    out << ",\n  \"ddr_timeline\": {\n    \"bin_cycles\": " << Stats::kDdrBinCycles
        << ",\n    \"bytes\": [";
    const auto& bins = stats.ddr_bins();
    for (std::size_t i = 0; i < bins.size(); ++i) out << (i ? ", " : "") << bins[i];
    out << "]\n  }";
}

}  // namespace binofeat::model
