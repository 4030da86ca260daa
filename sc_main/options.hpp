// binofeat-sim's command line: the options, every --config and every --set, turned into a
// RunSpec, with the checks that need nothing but them; the usage text (--help) and the
// parameter list (--list-params).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "baseline.hpp"
#include "io/params.hpp"
#include "scene/scene.hpp"
#include "soc_config.hpp"

namespace binofeat::sim {

inline constexpr const char* kProgramName = "binofeat-sim";

// The input files; none: the built-in generated stereo sequence.
struct Inputs {
    std::vector<std::string> left, right;  // --left L... --right R... (globs expanded)
    std::vector<std::string> images;       // --image I... (globs expanded)
    std::vector<std::string> videos;       // --video A [B]
    // Whether the run plays files rather than the generated sequence.
    bool files() const { return !(left.empty() && images.empty() && videos.empty()); }
};

// --vcd and the window it keeps.
struct VcdOptions {
    static constexpr std::uint64_t kNoEnd = ~std::uint64_t{0};
    bool enabled = false;              // --vcd
    std::uint64_t start_cycle = 0;     // --vcd-start
    std::uint64_t end_cycle = kNoEnd;  // --vcd-end
    int first_frame = -1;              // --vcd-frames A[:B]; -1: no frame window
    int last_frame = -1;               // B (A without one)
    std::vector<std::string> blocks;   // --vcd-blocks; empty: every block
};

// --baseline and --write-baseline (docs/baselines.md).
struct BaselineOptions {
    std::string compare_path;                  // --baseline FILE ("" without)
    baseline::Json stored;                     // its content, checked
    std::string write_path;                    // --write-baseline FILE ("" without)
    std::vector<std::string> figure_patterns;  // --figures
    std::vector<std::string> tolerance_specs;  // --tolerance
};

// Everything a run is made of, as the command line and the configuration files give it. The
// parameter table points into `configuration`, `scene` and `scene_seed` (it writes config.cfg
// and stats.json's "config" once the run is over), so a RunSpec stays where it was made.
struct RunSpec {
    // The parameters at their defaults, registered in `parameters`.
    RunSpec();
    RunSpec(const RunSpec&) = delete;
    RunSpec& operator=(const RunSpec&) = delete;

    model::SocConfig configuration;
    SceneParams scene;   // the generated sequence (its size is the configuration's)
    int scene_seed = 0;  // scene.seed as the table holds it
    ParamTable parameters;

    Inputs inputs;
    int frames = -1;                    // --frames N; -1: the default for the input
    bool frames_auto = false;           // --frames auto
    int max_frames = 1000;              // --max-frames: the cap of --frames auto
    std::string output_folder = "out";  // --out
    VcdOptions vcd;
    BaselineOptions baseline;
    std::string ddr_trace;  // --ddr-trace FILE: the DDR's transactions ("" without)
    bool accuracy = false;  // --accuracy
    bool quiet = false;     // --quiet: no progress line
    bool strict = false;    // --strict: a degraded or unconverged run exits 6
    int threads;            // --threads; default: the cores
};

enum class Parsed {
    kRun,      // `spec` describes the run to make
    kPrinted,  // --help or --list-params printed their text: exit 0
};

// Reads the command line into `spec`: every option in the order given, then every --config (in
// the order given), then every --set (in the order given), wherever they stand; then the checks
// of the options against each other and the stored baseline. Throws ParamError (or InputError)
// with a one-line message on the first problem.
Parsed parse_options(int argc, char** argv, RunSpec& spec);

}  // namespace binofeat::sim
