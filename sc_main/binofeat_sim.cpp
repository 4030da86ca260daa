// binofeat-sim: builds the SoC from a configuration, runs it for --frames processed frames (or
// until the figures converge, or the input ends) and writes stats.json, features.csv,
// matches.csv, ethernet.pcap (and trace.vcd) into --out DIR. Exit status: 0 the run finished
// (ok, degraded or unconverged; 6 for the last two with --strict), 2 bad input or configuration
// (nothing written), 3 the watchdog stopped a run that could not keep up or stalled
// (everything measured until then is written, with its status and reason), 4 a figure moved
// outside its baseline, 130 / 143 / 129 interrupted by SIGINT / SIGTERM /
// SIGHUP (the frames done are written, status "interrupted"; a second signal leaves --out as it
// was). The output folder is replaced as a whole when the run ends (output_set.hpp).
#include <signal.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <systemc>
#include <thread>

#include "baseline.hpp"
#include "cli.hpp"
#include "common/resources.hpp"
#include "eval/eval.hpp"
#include "io/io.hpp"
#include "io/params.hpp"
#include "io/results.hpp"
#include "output_set.hpp"
#include "result_files.hpp"
#include "scene/scene.hpp"
#include "soc.hpp"
#include "stop_signals.hpp"

using namespace binofeat;
using namespace binofeat::model;

namespace {

const char* kUsage =
    "usage: binofeat-sim [--config FILE]... [--set key=value]... [--frames N|auto]\n"
    "                    [--max-frames N] [--out DIR] [--strict] [--quiet] [--threads N]\n"
    "                    [--left L... --right R... | --image I... | --video A [B]]\n"
    "                    [--vcd [--vcd-start CYCLE] [--vcd-end CYCLE] [--vcd-frames A[:B]]\n"
    "                           [--vcd-blocks BLOCK,...]]\n"
    "                    [--baseline FILE] [--write-baseline FILE [--figures PATTERNS]...\n"
    "                                                         [--tolerance PATTERN=REL]...]\n"
    "                    [--accuracy]\n"
    "       binofeat-sim [--config FILE]... [--set key=value]... --list-params\n"
    "       binofeat-sim --help\n"
    "Options:\n"
    "  --config FILE        a file of 'key = value' lines; several apply in the order given\n"
    "  --set key=value      one parameter (--list-params); every --set applies after every\n"
    "                       --config, in the order given, wherever they stand\n"
    "  --list-params        every parameter with its value, unit, meaning and range; exit 0\n"
    "  --frames N|auto      processed frames (1..65535; default 10 for the generated sequence,\n"
    "                       the whole input otherwise); auto: until the figures converge\n"
    "  --max-frames N       the cap of --frames auto (8..65535, default 1000)\n"
    "  --out DIR            the output folder (default out), replaced as a whole at the end\n"
    "  --left L... --right R...  stereo image files (lists or globs), one pair per frame\n"
    "  --image I...         monocular image files; --video A [B]: one (monocular) or two videos\n"
    "                       (without an input: the built-in generated stereo sequence)\n"
    "  --vcd                write DIR/trace.vcd; --vcd-start/--vcd-end CYCLE keep a window of PL\n"
    "                       cycles, --vcd-frames A[:B] the span of processed frames A..B,\n"
    "                       --vcd-blocks keeps some blocks (camera_L, camera_R, capture_L,\n"
    "                       capture_R, frame_buffers, ddr, rectifier, feature_extractor,\n"
    "                       multi_buffer, match_executor, tx_fifo, dma, arm, ethernet)\n"
    "  --baseline FILE      compare the figures with a stored baseline (docs/baselines.md)\n"
    "  --write-baseline FILE  store the figures as a baseline; with --figures PATTERNS (glob\n"
    "                       patterns over figure names, comma-separated, repeatable) only those,\n"
    "                       with --tolerance PATTERN=REL (repeatable) their relative tolerance\n"
    "  --accuracy           score the matches against the generated sequence's ground truth\n"
    "  --threads N          worker threads that read and extract ahead (1..256; default: the\n"
    "                       cores; 1: none); the outputs are the same either way\n"
    "  --strict             a degraded or unconverged run exits 6 instead of 0\n"
    "  --quiet              no progress line on stderr (a terminal gets a rewritten line, a\n"
    "                       log or pipe a plain line at most every 5 s)\n"
    "  --help, -h           this text; exit 0\n"
    "DIR/config.cfg repeats a run's parameters (--config DIR/config.cfg).\n"
    "Status (the summary's first line, stats.json's \"status\"; docs/timing.md): ok; degraded\n"
    "(completed but lost data: key-point records, results, camera frames or capture lines;\n"
    "the reason names each loss with its count); unconverged (--frames auto reached\n"
    "--max-frames first); unsustainable or stalled (the watchdog); interrupted (a signal).\n"
    "Exit status: 0 ok, degraded or unconverged; 6 degraded or unconverged with --strict;\n"
    "2 bad input or configuration (nothing written); 3 unsustainable or stalled (stats.json\n"
    "says why); 4 a figure moved outside its baseline's tolerance; 130/143/129 interrupted by\n"
    "SIGINT/SIGTERM/SIGHUP at a frame boundary (the frames done are written; a second signal\n"
    "stops at once and leaves --out as it was).\n";

constexpr int kExitWatchdog = 3;
constexpr int kExitStrict = 6;  // --strict: the run completed but is degraded or unconverged
// Progress to a stream that is not a terminal: a plain line at most this often.
constexpr double kProgressSeconds = 5;

// SIGINT, SIGTERM, SIGHUP: the first asks the run to stop at the next frame boundary; a second
// one, or any once the simulation is over (the files are being written), stops at once and
// leaves the output folder as it was (or, once replaced, as this run wrote it). They are taken
// by the watcher thread of cli::watch_stop_signals, whatever threads the libraries started
// (docs/signals.md), so none lands in the middle of replacing the output folder.
std::atomic<int> g_signal{0};
std::atomic<bool> g_at_once{false};

void on_stop_signal(int sig) {
    if (g_signal == 0 && !g_at_once) {
        g_signal = sig;
        std::fprintf(stderr,
                     "binofeat-sim: %s: stopping after the frame in progress (again: at once)\n",
                     cli::signal_name(sig));
        return;
    }
    const bool unchanged = OutputSet::abandon();
    std::fprintf(
        stderr, "binofeat-sim: interrupted by %s; %s\n", cli::signal_name(sig),
        unchanged ? "the output folder is unchanged" : "the output folder holds this run's files");
    std::fflush(stderr);
    _exit(128 + sig);
}

struct Options {
    SocConfig cfg;
    SceneParams scene;
    int frames = -1;  // -1: the default for the input
    bool frames_auto = false;
    int max_frames = 1000;
    std::string out = "out";
    std::string baseline, write_baseline;
    bool list_params = false, accuracy = false;
    std::vector<std::string> left, right, images, videos;
    bool vcd = false, quiet = false;
    bool strict = false;  // a degraded or unconverged run exits kExitStrict
    std::vector<std::string> figure_patterns, tolerance_specs;  // --write-baseline's selection
    std::uint64_t vcd_start = 0, vcd_end = ~std::uint64_t{0};
    std::vector<std::string> vcd_blocks;
    int vcd_first_frame = -1, vcd_last_frame = -1;  // --vcd-frames A:B
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

void register_scene(ParamTable& t, SceneParams& s, int& seed) {
    t.add("scene.focal_px", &s.focal_px, 1, 1e7, "px", "generated scene: focal length");
    t.add("scene.baseline", &s.baseline, 0, 100, "m", "generated scene: stereo baseline");
    t.add("scene.motion_x", &s.motion_x, -10, 10, "m/frame", "generated scene: camera motion in x");
    t.add("scene.motion_y", &s.motion_y, -10, 10, "m/frame", "generated scene: camera motion in y");
    t.add("scene.motion_z", &s.motion_z, -10, 10, "m/frame", "generated scene: camera motion in z");
    t.add("scene.rotation_deg", &s.rotation_deg, -180, 180, "deg/frame",
          "generated scene: camera roll");
    t.add("scene.zoom", &s.zoom, 0.5, 2, "x/frame",
          "generated scene: focal-length factor per frame");
    t.add("scene.blur_sigma", &s.blur_sigma, 0, 20, "px", "generated scene: Gaussian blur");
    t.add("scene.noise_sigma", &s.noise_sigma, 0, 100, "grey", "generated scene: additive noise");
    t.add("scene.brightness_step", &s.brightness_step, -50, 50, "grey/frame",
          "generated scene: brightness change");
    t.add("scene.jpeg_quality", &s.jpeg_quality, 0, 100, "",
          "generated scene: JPEG quality (0 off)");
    t.add("scene.seed", &seed, 0, 2147483647, "", "generated scene: texture seed");
}

// A whole-number option value in [min, max]; a one-line error otherwise.
std::uint64_t whole_number(const std::string& option, const std::string& v, double min,
                           double max) {
    char* end = nullptr;
    const double n = std::strtod(v.c_str(), &end);
    const bool digits = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
    if (!digits || *end != '\0' || !(n >= min && n <= max) || n != std::floor(n)) {
        throw ParamError(option + " needs a whole number in [" +
                         std::to_string(static_cast<long long>(min)) + ", " +
                         std::to_string(static_cast<long long>(max)) + "], got '" + v + "'");
    }
    return static_cast<std::uint64_t>(n);
}

// The run's stereo and trace matches against the generated sequence's ground truth (a
// tolerance of 1.5 px, as binofeat-eval's): precision, and recall over the correspondences the
// key points offered. A trace match needs its previous frame to be the camera frame before.
// Frames are scored as they are written; only the frames that finished count.
class AccuracyCounter {
  public:
    // The sequence as the scene source plays it: as long as its motion allows, then again.
    AccuracyCounter(SceneParams scene, const Stats& stats)
        : scene_(longest(scene)), stats_(stats) {}

    void add(int fk, const std::vector<ImageFeatures>& images, const std::vector<Match>& matches) {
        using eval::Point;
        std::vector<Point> left, right;
        for (const ImageFeatures& f : images)
            for (const Feature& k : f.features)
                (f.camera == 'L' ? left : right)
                    .push_back({static_cast<double>(k.x), static_cast<double>(k.y)});
        const auto& frames = stats_.frames();
        const auto k = static_cast<std::size_t>(fk);
        if (k < frames.size() && frames[k].camera_frame >= 0) {
            Row row{fk, {}, {}};
            const int n = frames[k].camera_frame, length = scene_.params().frames;
            const SceneFrame gt = scene_.render(n % length, true);
            const bool has_prev = k > 0 && frames[k - 1].camera_frame == n - 1 && n % length != 0;
            const std::vector<Point> none;
            const std::vector<Point>& prev = prev_frame_ == fk - 1 ? prev_left_ : none;
            row.stereo.correspondences +=
                eval::stereo_correspondences(left, right, gt.disparity, tol_);
            if (has_prev)
                row.trace.correspondences +=
                    eval::trace_correspondences(left, prev, gt.prev_x, gt.prev_y, tol_.row);
            for (const Match& m : matches) {
                const Point a{static_cast<double>(m.x0), static_cast<double>(m.y0)},
                    b{static_cast<double>(m.x1), static_cast<double>(m.y1)};
                if (m.kind == MatchKind::Stereo) {
                    ++row.stereo.matches;
                    row.stereo.correct += eval::stereo_correct(a, b, gt.disparity, tol_);
                } else if (has_prev) {
                    ++row.trace.matches;
                    row.trace.correct += eval::trace_correct(a, b, gt.prev_x, gt.prev_y, tol_.row);
                }
            }
            rows_.push_back(row);
        }
        prev_left_ = std::move(left);
        prev_frame_ = fk;
    }

    nlohmann::ordered_json json() const {
        eval::MatchAccuracy stereo, trace;
        const auto& frames = stats_.frames();
        for (const Row& r : rows_) {
            if (!frames[static_cast<std::size_t>(r.frame)].done) continue;
            stereo.matches += r.stereo.matches;
            stereo.correct += r.stereo.correct;
            stereo.correspondences += r.stereo.correspondences;
            trace.matches += r.trace.matches;
            trace.correct += r.trace.correct;
            trace.correspondences += r.trace.correspondences;
        }
        auto j = [](const eval::MatchAccuracy& a) {
            return nlohmann::ordered_json{{"matches", a.matches},
                                          {"correct", a.correct},
                                          {"correspondences", a.correspondences},
                                          {"precision", a.precision()},
                                          {"recall", a.recall()}};
        };
        return {{"tolerance_px", tol_.disparity}, {"stereo", j(stereo)}, {"trace", j(trace)}};
    }

  private:
    static SceneParams longest(SceneParams p) {
        p.frames = std::max(p.frames, SceneGenerator::max_frames(p));
        return p;
    }
    struct Row {
        int frame;
        eval::MatchAccuracy stereo, trace;
    };
    const SceneGenerator scene_;
    const Stats& stats_;
    const eval::StereoTolerance tol_;
    std::vector<Row> rows_;
    std::vector<eval::Point> prev_left_;
    int prev_frame_ = -1;
};

}  // namespace

int sc_main(int argc, char** argv) {
    const char* prog = "binofeat-sim";
    Options o;
    try {
        ParamTable table;
        register_params(table, o.cfg);
        // A gentle motion keeps the sequence long and the trace matches plentiful (free-running
        // cameras may put several camera frames between two processed ones).
        o.scene.motion_x = 0.01;
        o.scene.motion_z = 0.01;
        int seed = static_cast<int>(o.scene.seed);
        register_scene(table, o.scene, seed);
        cli::Args args(argc, argv);
        // Every --config (in the order given), then every --set (in the order given), wherever
        // they stand on the command line.
        std::vector<std::string> configs, sets;
        while (!args.done()) {
            const std::string opt = args.next_option();
            if (opt == "--config") {
                configs.push_back(args.value(opt));
            } else if (opt == "--set") {
                sets.push_back(args.value(opt));
            } else if (opt == "--strict") {
                o.strict = true;
            } else if (opt == "--figures") {
                o.figure_patterns.push_back(args.value(opt));
            } else if (opt == "--tolerance") {
                o.tolerance_specs.push_back(args.value(opt));
            } else if (opt == "--frames") {
                // The UDP payload numbers frames with 16 bits.
                const std::string v = args.value(opt);
                if (v == "auto") {
                    o.frames_auto = true;
                } else {
                    o.frames = static_cast<int>(whole_number(opt, v, 1, 65535));
                }
            } else if (opt == "--max-frames") {
                o.max_frames = static_cast<int>(whole_number(opt, args.value(opt), 8, 65535));
            } else if (opt == "--out") {
                o.out = args.value(opt);
            } else if (opt == "--left") {
                o.left = expand_globs(args.values(opt));
            } else if (opt == "--right") {
                o.right = expand_globs(args.values(opt));
            } else if (opt == "--image") {
                o.images = expand_globs(args.values(opt));
            } else if (opt == "--video") {
                o.videos = args.values(opt);
            } else if (opt == "--vcd") {
                o.vcd = true;
            } else if (opt == "--vcd-start") {
                o.vcd_start = whole_number(opt, args.value(opt), 0, 1e15);
            } else if (opt == "--vcd-end") {
                o.vcd_end = whole_number(opt, args.value(opt), 0, 1e15);
            } else if (opt == "--vcd-frames") {
                const std::string v = args.value(opt);
                const auto colon = v.find(':');
                o.vcd_first_frame = static_cast<int>(whole_number(opt, v.substr(0, colon), 0, 1e6));
                o.vcd_last_frame =
                    colon == std::string::npos
                        ? o.vcd_first_frame
                        : static_cast<int>(whole_number(opt, v.substr(colon + 1), 0, 1e6));
                if (o.vcd_last_frame < o.vcd_first_frame) {
                    throw ParamError("--vcd-frames A:B needs A <= B, got '" + v + "'");
                }
            } else if (opt == "--vcd-blocks") {
                std::stringstream ss(args.value(opt));
                for (std::string b; std::getline(ss, b, ',');) o.vcd_blocks.push_back(b);
            } else if (opt == "--threads") {
                o.threads = static_cast<int>(whole_number(opt, args.value(opt), 1, 256));
            } else if (opt == "--quiet") {
                o.quiet = true;
            } else if (opt == "--list-params") {
                o.list_params = true;
            } else if (opt == "--accuracy") {
                o.accuracy = true;
            } else if (opt == "--baseline") {
                o.baseline = args.value(opt);
            } else if (opt == "--write-baseline") {
                o.write_baseline = args.value(opt);
            } else if (opt == "--help" || opt == "-h") {
                std::cout << kUsage;
                return 0;
            } else {
                throw ParamError("unknown option '" + opt + "' (see --help)");
            }
        }
        for (const std::string& file : configs) table.load_file(file);
        for (const std::string& assignment : sets) table.set_assignment(assignment);
        if ((!o.figure_patterns.empty() || !o.tolerance_specs.empty()) && o.write_baseline.empty())
            throw ParamError("--figures and --tolerance need --write-baseline");
        const bool vcd_options = o.vcd_start != 0 || o.vcd_end != ~std::uint64_t{0} ||
                                 !o.vcd_blocks.empty() || o.vcd_first_frame >= 0;
        if (vcd_options && !o.vcd)
            throw ParamError("--vcd-start, --vcd-end, --vcd-frames and --vcd-blocks need --vcd");
        if (o.vcd_end != ~std::uint64_t{0} && o.vcd_start >= o.vcd_end)
            throw ParamError("--vcd-start " + std::to_string(o.vcd_start) +
                             " is not before --vcd-end " + std::to_string(o.vcd_end));
        if (o.list_params) {  // the values after every --config and --set
            std::cout << table.describe();
            return 0;
        }
        baseline::Json stored;
        if (!o.baseline.empty()) {
            std::ifstream in(o.baseline);
            if (!in) throw ParamError("cannot read baseline '" + o.baseline + "'");
            try {
                stored = baseline::Json::parse(in);
            } catch (const std::exception&) {
                throw ParamError("baseline '" + o.baseline + "' is not JSON");
            }
            if (const std::string bad = baseline::problem(stored); !bad.empty())
                throw ParamError("baseline '" + o.baseline + "' " + bad);
        }
        o.scene.seed = static_cast<std::uint32_t>(seed);
        // Inputs decide the mode where they say it.
        if (!o.images.empty()) table.set("soc.mode", "monocular");
        if (o.videos.size() == 1) table.set("soc.mode", "monocular");
        if (!o.left.empty() && o.right.empty())
            throw ParamError("--left needs --right (or use --image)");
        if (o.videos.size() > 2)
            throw ParamError("--video takes one (monocular) or two (left right) files");
        // --threads 1: no thread but this one, in the scene generator's parallel loops too.
        std::optional<tbb::global_control> one_thread;
        if (o.threads == 1) one_thread.emplace(tbb::global_control::max_allowed_parallelism, 1);
        std::unique_ptr<FrameSource> source;
        if (!o.images.empty()) {
            source = make_file_source(o.images, {});
        } else if (!o.left.empty()) {
            source = make_file_source(o.left, o.right);
        } else if (!o.videos.empty()) {
            source = make_video_source(o.videos[0], o.videos.size() > 1 ? o.videos[1] : "");
        }
        validate(o.cfg);
        if (o.accuracy && source)
            throw ParamError("--accuracy needs the generated sequence (its ground truth)");
        if (!source) {
            o.scene.width = o.cfg.width;
            o.scene.height = o.cfg.height;
            source = make_scene_source(o.scene, o.cfg.cameras());
        }
        Tracer tracer;
        const sc_core::sc_time pl_period(1e6 / o.cfg.pl_clock_mhz, sc_core::SC_PS);
        if (o.vcd_first_frame >= 0) {
            tracer.enable_frames(o.vcd_blocks, o.vcd_first_frame, o.vcd_last_frame);
        } else if (o.vcd) {
            Tracer::Window w;
            w.start = pl_period * static_cast<double>(o.vcd_start);
            if (o.vcd_end != ~std::uint64_t{0}) w.end = pl_period * static_cast<double>(o.vcd_end);
            tracer.enable(o.vcd_blocks, w);
        }
        sc_core::sc_report_handler::set_actions("/IEEE_Std_1666/deprecated",
                                                sc_core::SC_DO_NOTHING);
        // The end of a run is ours to report, not the kernel's ("Simulation stopped by user").
        sc_core::sc_report_handler::set_actions("/OSCI/SystemC", sc_core::SC_INFO,
                                                sc_core::SC_DO_NOTHING);
        RunLength length;
        length.until_steady = o.frames_auto;
        const bool files = !(o.left.empty() && o.images.empty() && o.videos.empty());
        length.frames = o.frames_auto ? o.max_frames : o.frames > 0 ? o.frames : files ? 65535 : 10;
        length.interrupted = [] { return g_signal != 0; };
        // The frames a run can reach, where the input says it before the run.
        int reachable = length.frames;
        if (!o.images.empty()) reachable = std::min<int>(reachable, o.images.size());
        if (!o.left.empty())
            reachable = std::min<int>(reachable, std::min(o.left.size(), o.right.size()));
        if (o.vcd_last_frame >= reachable && o.videos.empty()) {
            throw ParamError("--vcd-frames " + std::to_string(o.vcd_first_frame) + ":" +
                             std::to_string(o.vcd_last_frame) + " is past the run, which has " +
                             std::to_string(reachable) + " frames (0.." +
                             std::to_string(reachable - 1) + ")");
        }

        OutputSet out(o.out);
        ResultFiles results(out.staging(), o.out);
        Soc soc("soc", o.cfg, *source, length, tracer, results, o.threads);
        if (const std::string bad = tracer.unknown_blocks(); !bad.empty())
            throw ParamError("--vcd-blocks: " + bad);
        std::optional<AccuracyCounter> accuracy;
        if (o.accuracy) {
            accuracy.emplace(o.scene, soc.stats);
            results.on_frame = [&accuracy](int k, const std::vector<ImageFeatures>& f,
                                           const std::vector<Match>& m) { accuracy->add(k, f, m); };
        }
        if (o.vcd) tracer.open(out.file("trace.vcd"), o.out + "/trace.vcd");

        const auto wall0 = std::chrono::steady_clock::now();
        const std::uint64_t cpu0 = thread_cpu_ns();
        // Run in slices so that long runs show progress; the SoC stops itself.
        // A terminal gets one line rewritten after every slice (and cleared at the end, so the
        // summary's first line is the status); a log or a pipe gets a plain line at most every
        // kProgressSeconds.
        const sc_core::sc_time slice = pl_period * 5e6;
        const bool terminal = isatty(STDERR_FILENO) != 0;
        auto last_line = wall0;
        while (!soc.stopped() && sc_core::sc_get_status() != sc_core::SC_STOPPED) {
            sc_core::sc_start(slice);
            if (o.quiet || soc.stopped()) continue;
            const int done = soc.stats.frames_done();
            const double ms = sc_core::sc_time_stamp().to_seconds() * 1e3;
            if (terminal) {
                std::fprintf(stderr, "\r%s: %d frames done, %.1f ms simulated", prog, done, ms);
            } else if (const auto now = std::chrono::steady_clock::now();
                       std::chrono::duration<double>(now - last_line).count() >= kProgressSeconds) {
                last_line = now;
                std::fprintf(stderr, "%s: %d frames done, %.1f ms simulated\n", prog, done, ms);
            }
        }
        if (!o.quiet && terminal) std::fprintf(stderr, "\r\033[K");
        g_at_once = true;  // from here on a signal leaves the output folder as it was
        soc.advance_trace(true);
        soc.stats.flush();
        results.finish();
        // A trace window the run never reached: an error when the run ended as asked (nothing
        // is written); a run the watchdog or a signal stopped still writes its set.
        const bool trace_reached =
            !o.vcd ||
            (tracer.finish() && tracer.figures().start_ps <= sc_core::sc_time_stamp().value());
        if (!trace_reached && soc.completed()) {
            const std::string window = o.vcd_first_frame >= 0
                                           ? "--vcd-frames " + std::to_string(o.vcd_first_frame) +
                                                 ":" + std::to_string(o.vcd_last_frame)
                                           : "--vcd-start " + std::to_string(o.vcd_start);
            throw ParamError(window + " is past the run, which ended after " +
                             std::to_string(soc.stats.frames_done()) + " frames (cycle " +
                             std::to_string(soc.stats.cycles(sc_core::sc_time_stamp())) + ")");
        }
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        const double simulation_cpu = 1e-9 * static_cast<double>(thread_cpu_ns() - cpu0);
        const sc_core::sc_time end = sc_core::sc_time_stamp();
        const std::uint64_t cycles = soc.stats.cycles(end);
        const Performance perf = soc.performance();

        const auto count = [&](const std::string& k) { return soc.stats.counter(k); };
        const std::uint64_t lost_lines =
            count("capture_L.lost_lines") + count("capture_R.lost_lines");
        using J = nlohmann::ordered_json;
        J js;
        js["status"] = soc.status;
        js["reason"] = soc.reason;
        js["mode"] = o.cfg.mode;
        const J figures = stats_json(soc.stats, perf, end);
        for (const auto& [k, v] : figures.items()) js[k] = v;
        js["ddr"] = soc.ddr_figures(end);
        js["rectifier_map"] = soc.rectifier->map_figures();
        // What the design point costs in FPGA resources (docs/resources.md).
        const std::vector<BlockCost> cost = estimate_resources(o.cfg);
        const Resources used = total(cost);
        const Device device = xc7z045();
        auto res_json = [](const Resources& r) {
            return J{{"lut", r.lut},
                     {"lutram", r.lutram},
                     {"ff", r.ff},
                     {"bram", r.bram},
                     {"dsp", r.dsp}};
        };
        J blocks = J::object();
        for (const BlockCost& b : cost) {
            blocks[b.block] = res_json(b.r);
            blocks[b.block]["basis"] = b.basis;
        }
        const std::vector<std::string> over = exceeded(used, device);
        js["resources"] = {
            {"blocks", blocks},
            {"matcher", res_json(matcher(cost))},
            {"total", res_json(used)},
            {"device", {{"part", device.part}, {"capacity", res_json(device.capacity)}}},
            {"utilisation",
             {{"lut", (used.lut + used.lutram) / device.capacity.lut},
              {"lutram", used.lutram / device.capacity.lutram},
              {"ff", used.ff / device.capacity.ff},
              {"bram", used.bram / device.capacity.bram},
              {"dsp", used.dsp / device.capacity.dsp}}},
            {"fits", over.empty()},
            {"exceeds", over}};
        js["frames_processed"] = soc.stats.frames_done();
        js["frames_in_flight"] =
            static_cast<int>(soc.stats.frames().size()) - soc.stats.frames_done();
        js["drops"] = {{"camera_frames_no_bank", count("frames_dropped_no_bank")},
                       {"camera_frames_overwritten", count("frames_overwritten")},
                       {"camera_frames_overflow", count("frames_dropped_overflow")},
                       {"capture_lost_lines", lost_lines},
                       {"records", count("records_dropped")},
                       {"results", count("dma.results_dropped")}};
        js["matches"] = results.matches();
        if (accuracy) js["accuracy"] = accuracy->json();
        if (o.vcd) {
            const Tracer::Figures& t = tracer.figures();
            js["trace"] = {
                {"start_cycle", trace_reached ? J(soc.stats.cycles(t.start_ps))
                                              : J()},           // the run stopped before the window
                {"end_cycle", t.end_ps == Tracer::kNever ? J()  // no end: every change recorded
                                                         : J(soc.stats.cycles(t.end_ps))},
                {"changes", t.changes_written},
                {"late_changes", t.late_changes},
                {"peak_buffered_changes", t.peak_buffered}};
        }
        js["input"] = source->describe();
        // An input cut short (a truncated video) plays up to the cut and says so.
        const std::vector<std::string> cut_short = source->cut_short();
        js["inputs"] = {{"truncated", cut_short.size()}, {"truncated_inputs", cut_short}};
        js["simulator"] = {
            {"wall_seconds", wall},
            {"simulated_cycles_per_second", wall > 0 ? cycles / wall : 0.0},
            {"frames_per_wall_second", wall > 0 ? soc.stats.frames_done() / wall : 0.0},
            // The simulation thread's own CPU time: below the wall time by what it waited for
            // the workers (or was kept from its core).
            {"simulation_thread_cpu_seconds", simulation_cpu},
            {"worker_cpu_seconds", soc.worker_cpu_seconds()},
            {"threads", o.threads},
            {"extractor_rows_from_workers", soc.rows_expected_share()}};
        js["config"] = J::parse(table.to_json(0));
        {
            // The per-frame records and the DDR timeline are written one by one (a long run's
            // would otherwise be built as one JSON value at the end).
            std::ofstream f(out.file("stats.json"), std::ios::binary | std::ios::trunc);
            std::string head = js.dump(2);
            head.erase(head.size() - 2);  // "\n}"
            f << head << ",\n  ";
            write_frames_json(f, soc.stats);
            f << "\n}\n";
            f.close();
            if (!f) throw InputError(write_error(o.out + "/stats.json", errno ? errno : EIO));
        }
        std::string command = "binofeat-sim";
        for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
        out.write("config.cfg", "# The effective parameters of: " + command +
                                    "\n# Repeat the run with --config this file (and the same "
                                    "inputs and --frames).\n" +
                                    table.to_config());
        // The baseline is written whole before the folder is replaced, and takes its name after:
        // a baseline that cannot be written fails the run (exit 2) with --out and the earlier
        // baseline as they were.
        std::optional<PendingFile> new_baseline;
        if (!o.write_baseline.empty()) {
            new_baseline.emplace(o.write_baseline,
                                 baseline::make(baseline::Json::parse(js.dump()), command,
                                                o.figure_patterns, o.tolerance_specs)
                                         .dump(2) +
                                     "\n");
            if (!new_baseline->error().empty()) throw InputError(new_baseline->error());
        }
        out.commit();
        if (new_baseline)
            if (const std::string error = new_baseline->publish(); !error.empty())
                throw InputError(error);

        std::printf("%-28s %s\n", "status", (soc.status + ": " + soc.reason).c_str());
        std::string lost_line;
        for (const Soc::Loss& l : soc.losses())
            lost_line += (lost_line.empty() ? "" : ", ") + l.what;
        std::printf("%-28s %s\n", "lost", lost_line.empty() ? "nothing" : lost_line.c_str());
        std::printf("%-28s %s, %s cameras\n", "mode", o.cfg.mode.c_str(),
                    o.cfg.camera.mode.c_str());
        std::printf("%-28s %s%s\n", "input", source->describe().c_str(),
                    cut_short.empty() ? "" : "  (CUT SHORT: see the warning)");
        std::printf("%-28s %d processed, %d in flight at the end\n", "frames",
                    soc.stats.frames_done(),
                    static_cast<int>(soc.stats.frames().size()) - soc.stats.frames_done());
        std::printf(
            "%-28s %llu camera frames without a free bank, %llu overwritten, %llu lost "
            "to a capture overflow (%llu lines)\n",
            "dropped frames", static_cast<unsigned long long>(count("frames_dropped_no_bank")),
            static_cast<unsigned long long>(count("frames_overwritten")),
            static_cast<unsigned long long>(count("frames_dropped_overflow")),
            static_cast<unsigned long long>(lost_lines));
        std::printf("%-28s %llu records (full multi-buffer section), %llu results (result ring)\n",
                    "dropped data", static_cast<unsigned long long>(count("records_dropped")),
                    static_cast<unsigned long long>(count("dma.results_dropped")));
        std::printf("%-28s %.3f (at %s; results leave at %.3f)\n", "fps", perf.fps,
                    perf.measured_at.empty() ? "-" : perf.measured_at.c_str(), perf.exit_fps);
        std::printf("%-28s %s\n", "bottleneck",
                    perf.bottleneck.empty() ? "-" : perf.bottleneck.c_str());
        std::string steady = perf.steady_state ? "yes" : "no";
        for (const std::string& r : perf.not_steady) steady += "; " + r;
        std::printf("%-28s %s\n", "steady state", steady.c_str());
        std::printf("%-28s %.1f\n", "frame period [cycles]", perf.frame_period_cycles);
        const J& lat = js["latency_cycles"];
        if (lat.contains("p50")) {
            std::printf("%-28s %.0f / %.0f / %.0f / %.0f\n", "latency p50/p95/p99/max [cyc]",
                        lat["p50"].get<double>(), lat["p95"].get<double>(),
                        lat["p99"].get<double>(), lat["max"].get<double>());
        }
        const J& ddr = js["ddr"];
        std::string ddr_line = std::to_string(100.0 * ddr["utilisation"].get<double>());
        ddr_line = ddr_line.substr(0, ddr_line.find('.') + 2) + " % (" + o.cfg.ddr.model;
        if (ddr.contains("device")) {
            const J& dev = ddr["device"];
            std::string busiest;
            double most = -1;
            for (const auto& [port, f] : ddr["ports"].items()) {
                for (const char* ch : {"read", "write"}) {
                    const double u = f[std::string(ch) + "_channel_utilisation"].get<double>();
                    if (u > most) {
                        most = u;
                        busiest = port + " " + ch;
                    }
                }
            }
            char buf[200];
            std::snprintf(buf, sizeof buf,
                          ": data bus %.1f %%, row hits %.1f %%, refresh %.1f %%; busiest port %s "
                          "%.1f %%",
                          100 * dev["data_bus_utilisation"].get<double>(),
                          100 * dev["row_hit_rate"].get<double>(),
                          100 * dev["refresh_share"].get<double>(), busiest.c_str(), 100 * most);
            ddr_line += buf;
        }
        std::printf("%-28s %s)\n", "DDR busy", ddr_line.c_str());
        std::printf(
            "%-28s %.0f LUT + %.0f LUTRAM (%.1f %%), %.0f FF, %.1f BRAM36 (%.1f %%), "
            "%.0f DSP of the %s%s\n",
            "FPGA resources", used.lut, used.lutram,
            100 * (used.lut + used.lutram) / device.capacity.lut, used.ff, used.bram,
            100 * used.bram / device.capacity.bram, used.dsp, device.part.c_str(),
            over.empty() ? "" : "  DOES NOT FIT");
        std::printf("%-28s %zu\n", "matches sent", results.matches());
        std::printf("%-28s %.2f s wall, %.2f frames/s, %.3g cycles/s\n", "simulator", wall,
                    soc.stats.frames_done() / wall, cycles / wall);
        std::printf("%-28s %s\n", "output", o.out.c_str());
        if (!o.write_baseline.empty())
            std::printf("%-28s %s\n", "baseline written", o.write_baseline.c_str());
        if (o.vcd) {
            const Tracer::Figures& t = tracer.figures();
            std::printf(
                "%-28s %s/trace.vcd: %zu changes%s\n", "trace", o.out.c_str(), t.changes_written,
                t.late_changes ? " (SOME CHANGES ARRIVED TOO LATE: see stats.json trace)" : "");
        }
        std::fflush(stdout);
        for (const std::string& line : cut_short)
            std::fprintf(stderr, "%s: warning: %s; the run used the frames before the cut\n", prog,
                         line.c_str());
        if (!o.baseline.empty()) {
            const auto rows = baseline::compare(stored, baseline::Json::parse(js.dump()));
            if (!baseline::passed(rows)) {
                std::printf("baseline %s: figures moved\n%s", o.baseline.c_str(),
                            baseline::table(rows).c_str());
                std::fprintf(stderr, "%s: figures moved outside the tolerance of baseline %s\n",
                             prog, o.baseline.c_str());
                return baseline::kExitMoved;
            }
            std::printf("%-28s %s: every figure within its tolerance\n", "baseline",
                        o.baseline.c_str());
        }
        if (soc.status == "interrupted") {
            std::fprintf(stderr, "%s: interrupted by %s after %d frames; their figures are in %s\n",
                         prog, cli::signal_name(g_signal), soc.stats.frames_done(), o.out.c_str());
            return 128 + g_signal;
        }
        if (!soc.completed()) {
            std::fprintf(stderr, "%s: %s: %s (figures so far in %s/stats.json)\n", prog,
                         soc.status.c_str(), soc.reason.c_str(), o.out.c_str());
            return kExitWatchdog;
        }
        if (soc.status != "ok" && o.strict) {
            std::fprintf(stderr, "%s: --strict: the run is %s: %s\n", prog, soc.status.c_str(),
                         soc.reason.c_str());
            return kExitStrict;
        }
        return 0;
    } catch (const std::exception& e) {
        // The output folder is as it was: the staging folder went with the OutputSet.
        return cli::fail(prog, e.what());
    }
}

// The program owns main: SystemC reads SYSTEMC_DISABLE_COPYRIGHT_MESSAGE when its kernel is first
// created, before sc_main runs, so the banner is switched off here (stderr carries only the
// program's own one-line messages).
int main(int argc, char** argv) {
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0);
    try {
        binofeat::cli::watch_stop_signals(on_stop_signal);  // before the program's own threads
    } catch (const std::exception& e) {
        return binofeat::cli::fail("binofeat-sim", e.what());
    }
    return sc_core::sc_elab_and_sim(argc, argv);
}
