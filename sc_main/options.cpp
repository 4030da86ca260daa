#include "options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli.hpp"
#include "common/figures.hpp"
#include "io/io.hpp"

namespace binofeat::sim {

namespace {

const char* kUsage =
    "usage: binofeat-sim [--config FILE]... [--set key=value]... [--frames N|auto]\n"
    "                    [--max-frames N] [--out DIR] [--strict] [--quiet] [--threads N]\n"
    "                    [--left L... --right R... | --image I... | --video A [B]]\n"
    "                    [--vcd [--vcd-start CYCLE] [--vcd-end CYCLE] [--vcd-frames A[:B]]\n"
    "                           [--vcd-blocks BLOCK,...]]\n"
    "                    [--baseline FILE] [--write-baseline FILE [--figures PATTERNS]...\n"
    "                                                         [--tolerance PATTERN=REL]...]\n"
    "                    [--accuracy] [--ddr-trace FILE]\n"
    "       binofeat-sim [--config FILE]... [--set key=value]... --list-params\n"
    "       binofeat-sim --list-stats\n"
    "       binofeat-sim --help\n"
    "Options:\n"
    "  --config FILE        a file of 'key = value' lines; several apply in the order given\n"
    "  --set key=value      one parameter (--list-params); every --set applies after every\n"
    "                       --config, in the order given, wherever they stand\n"
    "  --list-params        every parameter with its value, unit, meaning and range; exit 0\n"
    "  --list-stats         every figure of stats.json with its unit, block and meaning (also\n"
    "                       DIR/stats_schema.json; docs/reading_results.md); exit 0\n"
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
    "  --ddr-trace FILE     write every transaction the ports hand the DDR controller to FILE\n"
    "                       (CSV: time, port, master, read/write, address, bytes, response\n"
    "                       time) and the requests to FILE with extension .stl (DRAMSys's\n"
    "                       trace player); binofeat-ddr-replay FILE checks it (docs/formats.md)\n"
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

void register_scene(ParamTable& table, SceneParams& scene, int& seed) {
    table.add("scene.focal_px", &scene.focal_px, 1, 1e7, "px", "generated scene: focal length");
    table.add("scene.baseline", &scene.baseline, 0, 100, "m", "generated scene: stereo baseline");
    table.add("scene.motion_x", &scene.motion_x, -10, 10, "m/frame",
              "generated scene: camera motion in x");
    table.add("scene.motion_y", &scene.motion_y, -10, 10, "m/frame",
              "generated scene: camera motion in y");
    table.add("scene.motion_z", &scene.motion_z, -10, 10, "m/frame",
              "generated scene: camera motion in z");
    table.add("scene.rotation_deg", &scene.rotation_deg, -180, 180, "deg/frame",
              "generated scene: camera roll");
    table.add("scene.zoom", &scene.zoom, 0.5, 2, "x/frame",
              "generated scene: focal-length factor per frame");
    table.add("scene.blur_sigma", &scene.blur_sigma, 0, 20, "px", "generated scene: Gaussian blur");
    table.add("scene.noise_sigma", &scene.noise_sigma, 0, 100, "grey",
              "generated scene: additive noise");
    table.add("scene.brightness_step", &scene.brightness_step, -50, 50, "grey/frame",
              "generated scene: brightness change");
    table.add("scene.jpeg_quality", &scene.jpeg_quality, 0, 100, "",
              "generated scene: JPEG quality (0 off)");
    table.add("scene.seed", &seed, 0, 2147483647, "", "generated scene: texture seed");
}

// A whole-number option value in [min, max]; a one-line error otherwise.
std::uint64_t whole_number(const std::string& option, const std::string& value, double min,
                           double max) {
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    const bool digits =
        !value.empty() && value.find_first_not_of("0123456789") == std::string::npos;
    if (!digits || *end != '\0' || !(number >= min && number <= max) ||
        number != std::floor(number)) {
        throw ParamError(option + " needs a whole number in [" +
                         std::to_string(static_cast<long long>(min)) + ", " +
                         std::to_string(static_cast<long long>(max)) + "], got '" + value + "'");
    }
    return static_cast<std::uint64_t>(number);
}

// --vcd-frames A[:B].
void read_vcd_frames(const std::string& option, const std::string& value, VcdOptions& vcd) {
    const auto colon = value.find(':');
    vcd.first_frame = static_cast<int>(whole_number(option, value.substr(0, colon), 0, 1e6));
    vcd.last_frame = colon == std::string::npos
                         ? vcd.first_frame
                         : static_cast<int>(whole_number(option, value.substr(colon + 1), 0, 1e6));
    if (vcd.last_frame < vcd.first_frame) {
        throw ParamError("--vcd-frames A:B needs A <= B, got '" + value + "'");
    }
}

// The options that shape the trace (--vcd and its window).
bool read_vcd_option(const std::string& option, cli::Args& args, VcdOptions& vcd) {
    if (option == "--vcd") {
        vcd.enabled = true;
    } else if (option == "--vcd-start") {
        vcd.start_cycle = whole_number(option, args.value(option), 0, 1e15);
    } else if (option == "--vcd-end") {
        vcd.end_cycle = whole_number(option, args.value(option), 0, 1e15);
    } else if (option == "--vcd-frames") {
        read_vcd_frames(option, args.value(option), vcd);
    } else if (option == "--vcd-blocks") {
        std::stringstream list(args.value(option));
        for (std::string block; std::getline(list, block, ',');) vcd.blocks.push_back(block);
    } else {
        return false;
    }
    return true;
}

// The options that choose the input, the run's length and the worker threads.
bool read_run_option(const std::string& option, cli::Args& args, RunSpec& spec) {
    if (option == "--frames") {
        // The UDP payload numbers frames with 16 bits.
        const std::string value = args.value(option);
        if (value == "auto") {
            spec.frames_auto = true;
        } else {
            spec.frames = static_cast<int>(whole_number(option, value, 1, 65535));
        }
    } else if (option == "--max-frames") {
        spec.max_frames = static_cast<int>(whole_number(option, args.value(option), 8, 65535));
    } else if (option == "--left") {
        spec.inputs.left = expand_globs(args.values(option));
    } else if (option == "--right") {
        spec.inputs.right = expand_globs(args.values(option));
    } else if (option == "--image") {
        spec.inputs.images = expand_globs(args.values(option));
    } else if (option == "--video") {
        spec.inputs.videos = args.values(option);
    } else if (option == "--threads") {
        spec.threads = static_cast<int>(whole_number(option, args.value(option), 1, 256));
    } else {
        return false;
    }
    return true;
}

// The options that shape the reports: the output folder, the baselines, the accuracy, the DDR
// trace, the exit status (--strict) and the progress line (--quiet).
bool read_report_option(const std::string& option, cli::Args& args, RunSpec& spec) {
    if (option == "--out") {
        spec.output_folder = args.value(option);
    } else if (option == "--strict") {
        spec.strict = true;
    } else if (option == "--quiet") {
        spec.quiet = true;
    } else if (option == "--accuracy") {
        spec.accuracy = true;
    } else if (option == "--ddr-trace") {
        spec.ddr_trace = args.value(option);
    } else if (option == "--baseline") {
        spec.baseline.compare_path = args.value(option);
    } else if (option == "--write-baseline") {
        spec.baseline.write_path = args.value(option);
    } else if (option == "--figures") {
        spec.baseline.figure_patterns.push_back(args.value(option));
    } else if (option == "--tolerance") {
        spec.baseline.tolerance_specs.push_back(args.value(option));
    } else {
        return false;
    }
    return true;
}

// What the command line says besides the options read into the RunSpec: every --config and every
// --set in the order given, --list-params, and --help (which ends the reading).
struct CommandLine {
    std::vector<std::string> configs, sets;
    bool list_params = false;
    bool list_stats = false;
    bool help = false;
};

CommandLine read_command_line(int argc, char** argv, RunSpec& spec) {
    CommandLine line;
    cli::Args args(argc, argv);
    while (!args.done()) {
        const std::string option = args.next_option();
        if (option == "--config") {
            line.configs.push_back(args.value(option));
        } else if (option == "--set") {
            line.sets.push_back(args.value(option));
        } else if (option == "--list-params") {
            line.list_params = true;
        } else if (option == "--list-stats") {
            line.list_stats = true;
        } else if (option == "--help" || option == "-h") {
            line.help = true;
            return line;
        } else if (!read_vcd_option(option, args, spec.vcd) &&
                   !read_run_option(option, args, spec) &&
                   !read_report_option(option, args, spec)) {
            throw ParamError("unknown option '" + option + "' (see --help)");
        }
    }
    return line;
}

// The options that only make sense with another one.
void check_option_pairs(const RunSpec& spec) {
    const BaselineOptions& baseline_options = spec.baseline;
    if ((!baseline_options.figure_patterns.empty() || !baseline_options.tolerance_specs.empty()) &&
        baseline_options.write_path.empty())
        throw ParamError("--figures and --tolerance need --write-baseline");
    const VcdOptions& vcd = spec.vcd;
    const bool vcd_options = vcd.start_cycle != 0 || vcd.end_cycle != VcdOptions::kNoEnd ||
                             !vcd.blocks.empty() || vcd.first_frame >= 0;
    if (vcd_options && !vcd.enabled)
        throw ParamError("--vcd-start, --vcd-end, --vcd-frames and --vcd-blocks need --vcd");
    if (vcd.end_cycle != VcdOptions::kNoEnd && vcd.start_cycle >= vcd.end_cycle)
        throw ParamError("--vcd-start " + std::to_string(vcd.start_cycle) +
                         " is not before --vcd-end " + std::to_string(vcd.end_cycle));
}

// The baseline --baseline names, read and checked.
baseline::Json read_stored_baseline(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw ParamError("cannot read baseline '" + path + "'");
    baseline::Json stored;
    try {
        stored = baseline::Json::parse(in);
    } catch (const std::exception&) {
        throw ParamError("baseline '" + path + "' is not JSON");
    }
    if (const std::string bad = baseline::problem(stored); !bad.empty())
        throw ParamError("baseline '" + path + "' " + bad);
    return stored;
}

// The inputs decide the mode where they say it, and must be whole.
void check_inputs(RunSpec& spec) {
    const Inputs& inputs = spec.inputs;
    if (!inputs.images.empty()) spec.parameters.set("soc.mode", "monocular");
    if (inputs.videos.size() == 1) spec.parameters.set("soc.mode", "monocular");
    if (!inputs.left.empty() && inputs.right.empty())
        throw ParamError("--left needs --right (or use --image)");
    if (inputs.videos.size() > 2)
        throw ParamError("--video takes one (monocular) or two (left right) files");
}

}  // namespace

RunSpec::RunSpec() : threads(static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))) {
    model::register_params(parameters, configuration);
    // A gentle motion keeps the sequence long and the trace matches plentiful (free-running
    // cameras may put several camera frames between two processed ones).
    scene.motion_x = 0.01;
    scene.motion_z = 0.01;
    scene_seed = static_cast<int>(scene.seed);
    register_scene(parameters, scene, scene_seed);
}

Parsed parse_options(int argc, char** argv, RunSpec& spec) {
    const CommandLine line = read_command_line(argc, argv, spec);
    if (line.help) {
        std::cout << kUsage;
        return Parsed::kPrinted;
    }
    if (line.list_stats) {
        model::FigureRegistry figures;
        model::register_figures(figures, spec.configuration);
        std::cout << figures.describe();
        return Parsed::kPrinted;
    }
    for (const std::string& file : line.configs) spec.parameters.load_file(file);
    for (const std::string& assignment : line.sets) spec.parameters.set_assignment(assignment);
    check_option_pairs(spec);
    if (line.list_params) {  // the values after every --config and --set
        std::cout << spec.parameters.describe();
        return Parsed::kPrinted;
    }
    if (!spec.baseline.compare_path.empty())
        spec.baseline.stored = read_stored_baseline(spec.baseline.compare_path);
    spec.scene.seed = static_cast<std::uint32_t>(spec.scene_seed);
    check_inputs(spec);
    return Parsed::kRun;
}

}  // namespace binofeat::sim
