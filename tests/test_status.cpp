// A run's status says whether it can be believed: a run that lost data is "degraded" (exit 0,
// 6 with --strict) and its reason names each loss with its count; frames a sensor never sends
// are not losses; --frames auto that reached its cap is "unconverged". Also what a user types:
// --config and --set apply in a fixed order wherever they stand, a mistyped parameter names the
// nearest one, the ranges --list-params prints are the ones the checks enforce, and a baseline
// of chosen figures with a tolerance passes or fails what it should (docs/timing.md, "When a
// run stops"; docs/parameters.md).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "io/params.hpp"
#include "program.hpp"
#include "soc_config.hpp"

using binofeat::test::slurp;
using nlohmann::json;

namespace {

const std::string kSim = BINOFEAT_BINARY_DIR "/binofeat-sim";
const std::string kRef = BINOFEAT_BINARY_DIR "/binofeat-ref";
const std::string kPaper = "--config " BINOFEAT_SOURCE_DIR "/configs/paper.cfg ";

// Runs binofeat-sim into `dir` with its stdout in dir.out and stderr in dir.err; returns its
// exit status.
int sim(const std::string& dir, const std::string& args) {
    std::system(("rm -rf " + dir).c_str());
    const int rc = std::system(
        (kSim + " --quiet --out " + dir + " " + args + " >" + dir + ".out 2>" + dir + ".err")
            .c_str());
    return WEXITSTATUS(rc);
}

json stats(const std::string& dir) {
    const std::string text = slurp(dir + "/stats.json");
    return text.empty() ? json() : json::parse(text);
}

std::string first_line(const std::string& file) {
    std::istringstream in(slurp(file));
    std::string line;
    std::getline(in, line);
    return line;
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// One kind of loss: the run completes, exits 0 (6 with --strict), is "degraded" in stats.json
// and on the summary's first line, and the reason names the loss with its count.
struct Loss {
    std::string name, args, drop_key, words;
};

class Degraded : public ::testing::TestWithParam<Loss> {};

TEST_P(Degraded, ARunThatLostDataIsDegradedAndSaysWhatItLost) {
    const Loss& l = GetParam();
    const std::string dir = "status_" + l.name;
    ASSERT_EQ(0, sim(dir, l.args)) << slurp(dir + ".err");
    const json js = stats(dir);
    EXPECT_EQ("degraded", js["status"]) << js["reason"];
    const std::uint64_t lost = js["drops"][l.drop_key];
    EXPECT_GT(lost, 0u);
    const std::string reason = js["reason"];
    EXPECT_TRUE(contains(reason, std::to_string(lost) + " " + l.words)) << reason;
    const std::string first = first_line(dir + ".out");
    EXPECT_EQ(0u, first.rfind("status", 0)) << first;
    EXPECT_TRUE(contains(first, "degraded: ")) << first;
    EXPECT_TRUE(contains(slurp(dir + ".out"), std::to_string(lost) + " " + l.words));
    EXPECT_EQ(6, sim(dir + "_strict", "--strict " + l.args)) << slurp(dir + "_strict.err");
    EXPECT_EQ("degraded", stats(dir + "_strict")["status"]);
    EXPECT_TRUE(contains(slurp(dir + "_strict.err"), "--strict"));
}

INSTANTIATE_TEST_SUITE_P(
    EachKind, Degraded,
    ::testing::Values(
        // The case: two match cores at threshold 5 fill the sections.
        Loss{"records", kPaper + "--set algo.threshold=5 --set me.cores=2 --frames 8", "records",
             "key-point records (full multi-buffer section)"},
        Loss{"results", kPaper + "--set dma.ring_bytes=1024 --frames 8", "results",
             "results (result ring)"},
        // A DDR path a little too slow: a few frames lose lines, the run goes on.
        Loss{"overflow", kPaper + "--set ddr.model=ideal --set ddr.bytes_per_cycle=3 --frames 8",
             "camera_frames_overflow", "camera frames lost to a capture overflow"},
        Loss{"lines", kPaper + "--set ddr.model=ideal --set ddr.bytes_per_cycle=3 --frames 8",
             "capture_lost_lines", "capture lines"},
        // Free-running sensors faster than the SoC (186 fps against 162.76).
        Loss{"no_bank",
             kPaper + "--set camera.mode=free_running --set camera.pclk_mhz=60 --frames 12",
             "camera_frames_no_bank", "camera frames without a free bank"},
        Loss{"overwritten",
             kPaper + "--set camera.mode=free_running --set camera.pclk_mhz=60 "
                      "--set frame_buffers.banks=3 --set frame_buffers.policy=overwrite_oldest "
                      "--frames 12",
             "camera_frames_overwritten", "camera frames overwritten"}),
    [](const ::testing::TestParamInfo<Loss>& info) { return info.param.name; });

// What a sensor never sends is not a loss: trigger-mode sensors that could run at 311 fps are
// triggered only when a bank pair is free, and a free-running 60 fps sensor feeds a SoC that
// could take 162 fps; both runs are ok and every drop counter is 0.
TEST(Status, FramesASensorNeverSendsAreNotLosses) {
    for (const char* preset : {"paper", "dvp60"}) {
        const std::string dir = std::string("status_ok_") + preset;
        ASSERT_EQ(0, sim(dir, "--strict --config " BINOFEAT_SOURCE_DIR "/configs/" +
                                  std::string(preset) + ".cfg"))
            << slurp(dir + ".err");
        const json js = stats(dir);
        EXPECT_EQ("ok", js["status"]) << preset << ": " << js["reason"];
        for (const auto& [kind, n] : js["drops"].items()) EXPECT_EQ(0, n) << preset << " " << kind;
        EXPECT_EQ("status                       ok: 10 frames processed", first_line(dir + ".out"));
        EXPECT_TRUE(contains(slurp(dir + ".out"), "\nlost                         nothing\n"));
    }
    EXPECT_NEAR(60.0, stats("status_ok_dvp60")["fps"].get<double>(), 0.01);
}

// --frames auto that reaches --max-frames before the figures converge is "unconverged": exit 0,
// 6 with --strict. A slow Ethernet takes longer than 8 frames to fill its queues.
TEST(Status, FramesAutoAtItsCapIsUnconverged) {
    const std::string args = kPaper + "--frames auto --max-frames 8 --set eth.rate_mbps=10";
    ASSERT_EQ(0, sim("status_unconverged", args)) << slurp("status_unconverged.err");
    const json js = stats("status_unconverged");
    EXPECT_EQ("unconverged", js["status"]);
    EXPECT_TRUE(contains(js["reason"], "frame cap of 8 reached before the figures converged"))
        << js["reason"];
    EXPECT_FALSE(js["steady_state"].get<bool>());
    EXPECT_TRUE(contains(first_line("status_unconverged.out"), "unconverged: "));
    EXPECT_EQ(6, sim("status_unconverged_strict", "--strict " + args));
}

// Every --config applies first (in the order given), then every --set (in the order given),
// wherever they stand. The short section names of earlier versions (me.*, eth.*) stand for the
// blocks' names; what a run writes uses the blocks' names.
TEST(Options, ConfigThenSetWhateverTheirOrder) {
    {
        std::ofstream("status_a.cfg") << "match_executor.cores = 3\neth.rate_mbps = 100\n";
        std::ofstream("status_b.cfg") << "me.cores = 5\n";
    }
    const std::string out = "status_order.txt";
    ASSERT_EQ(0, WEXITSTATUS(std::system((kSim + " --set me.cores=2 --set eth.rate_mbps=200 " +
                                          "--config status_a.cfg --set eth.rate_mbps=300 " +
                                          "--config status_b.cfg --list-params >" + out)
                                             .c_str())));
    const std::string params = slurp(out);
    EXPECT_TRUE(std::regex_search(
        params, std::regex("\nmatch_executor\\.cores +2 .*\\{also me\\.cores\\}\n")))
        << params;
    EXPECT_TRUE(std::regex_search(params, std::regex("\nethernet\\.rate_mbps +300 "))) << params;
    EXPECT_TRUE(std::regex_search(
        params, std::regex("\ntx_fifo\\.depth .*\\{also me\\.tx_fifo_depth\\}\n")));
    ASSERT_EQ(0, WEXITSTATUS(std::system(
                     (kSim + " --config status_a.cfg --config status_b.cfg --list-params >" + out)
                         .c_str())));
    EXPECT_TRUE(std::regex_search(slurp(out), std::regex("\nmatch_executor\\.cores +5 ")));
    EXPECT_TRUE(std::regex_search(slurp(out), std::regex("\nethernet\\.rate_mbps +100 ")));
    // A file that names one parameter twice, once by its alias, is refused.
    { std::ofstream("status_twice.cfg") << "me.cores = 3\nmatch_executor.cores = 4\n"; }
    EXPECT_EQ(2, sim("status_twice", "--config status_twice.cfg --frames 1"));
    // The command: the --set before --config is kept.
    ASSERT_EQ(0, sim("status_set_first", "--set me.cores=2 " + kPaper + "--frames 3"));
    EXPECT_EQ(2, stats("status_set_first")["config"]["match_executor.cores"]);
    EXPECT_FALSE(stats("status_set_first")["config"].contains("me.cores"));
    const std::string written = slurp("status_set_first/config.cfg");
    EXPECT_TRUE(std::regex_search(written, std::regex("\nmatch_executor\\.cores +=  *2\n")))
        << written;
    EXPECT_EQ(std::string::npos, written.find("\nme.")) << written;
}

// A mistyped parameter names the nearest one; a name far from every parameter does not guess.
TEST(Options, UnknownParametersSuggestTheNearestName) {
    std::string err;
    EXPECT_EQ(2, binofeat::test::run_program(kSim, "--set me.core=2", &err));
    EXPECT_EQ("binofeat-sim: error: unknown parameter 'me.core' (did you mean 'me.cores'?)", err);
    EXPECT_EQ(2, binofeat::test::run_program(kSim, "--set zzz.qqq=2", &err));
    EXPECT_EQ("binofeat-sim: error: unknown parameter 'zzz.qqq' (see --list-params)", err);
    { std::ofstream("status_typo.cfg") << "# a typo\nddr.beat_byte = 4\n"; }
    EXPECT_EQ(2, binofeat::test::run_program(kSim, "--config status_typo.cfg", &err));
    EXPECT_EQ(
        "binofeat-sim: error: status_typo.cfg:2: unknown parameter 'ddr.beat_byte' (did you "
        "mean 'ddr.beat_bytes'?)",
        err);
    EXPECT_EQ(
        2, binofeat::test::run_program(kRef, "--set algo.treshold=5 --image x.png --out r", &err));
    EXPECT_EQ(
        "binofeat-ref: error: unknown parameter 'algo.treshold' (did you mean "
        "'algo.threshold'?)",
        err);
}

// The range --list-params prints for a number is the one the checks enforce: its ends pass the
// table and the cross-field checks (model::validate), one step outside is refused by the table.
// Ranges that depend on another parameter say so in their meaning and are listed here.
TEST(Options, PrintedRangesAreTheEnforcedOnes) {
    using binofeat::ParamTable;
    const ParamTable reference = [] {
        static binofeat::model::SocConfig c;
        ParamTable t;
        binofeat::model::register_params(t, c);
        return t;
    }();
    int checked = 0;
    for (const ParamTable::Entry& e : reference.entries()) {
        if (!ParamTable::is_numeric(e) || e.unit == "bool") continue;
        const bool integer = !std::holds_alternative<double*>(e.field);
        const double step = integer ? 1 : std::max(1e-6, 1e-9 * std::abs(e.max - e.min));
        auto text = [integer](double v) {
            std::ostringstream os;
            if (integer) {
                os << static_cast<long long>(v);
            } else {
                os.precision(17);
                os << v;
            }
            return os.str();
        };
        for (const double end : {e.min, e.max}) {
            binofeat::model::SocConfig c;
            ParamTable t;
            binofeat::model::register_params(t, c);
            // AXI3 bursts of the Zynq's HP ports: more than 16 beats need the ideal memory.
            if (e.name == "ddr.burst_beats" && end > 16) t.set("ddr.model", "ideal");
            // algo.inv_area_shift >= algo.response_frac_bits (a cross-field check).
            if (e.name == "algo.response_frac_bits") t.set("algo.inv_area_shift", "30");
            if (e.name == "algo.inv_area_shift") t.set("algo.response_frac_bits", "0");
            // The image and the stereo checks' limits fit soc.coordinate_bits (a cross-field
            // check): the widest records for the largest, a small image for the narrowest.
            const bool coordinate = e.name == "soc.width" || e.name == "soc.height" ||
                                    e.name == "algo.max_disparity" ||
                                    e.name == "algo.parallel_tolerance";
            if (coordinate && end > 1023) t.set("soc.coordinate_bits", "13");
            if (e.name == "soc.coordinate_bits" && end < 10) {
                t.set("soc.width", "256");
                t.set("soc.height", "256");
            }
            t.set(e.name, text(end));
            EXPECT_NO_THROW(binofeat::model::validate(c)) << e.name << " = " << text(end);
            ++checked;
        }
        ParamTable t = [] {
            static binofeat::model::SocConfig c;
            ParamTable table;
            binofeat::model::register_params(table, c);
            return table;
        }();
        EXPECT_THROW(t.set(e.name, text(e.min - step)), binofeat::ParamError) << e.name;
        EXPECT_THROW(t.set(e.name, text(e.max + step)), binofeat::ParamError) << e.name;
    }
    EXPECT_GT(checked, 90);
    // The case.
    std::string err;
    EXPECT_EQ(2, binofeat::test::run_program(kSim, "--set me.cores=0", &err));
    EXPECT_EQ("binofeat-sim: error: parameter 'me.cores' = 0 is out of range [1, 4096]", err);
    ASSERT_EQ(0, WEXITSTATUS(std::system((kSim + " --list-params > status_params.txt").c_str())));
    EXPECT_TRUE(contains(slurp("status_params.txt"), "[1, 4096]"));
    EXPECT_TRUE(contains(slurp("status_params.txt"),
                         "image width (at most 2^soc.coordinate_bits) "
                         "[57, 8192]"));
}

// Every option a program's parser takes is in its --help, and so are the exit codes.
TEST(Options, HelpListsEveryOptionAndTheExitCodes) {
    const std::pair<std::string, std::string> programs[] = {
        {kSim, BINOFEAT_SOURCE_DIR "/sc_main/options.cpp"},
        {kRef, BINOFEAT_SOURCE_DIR "/tools/binofeat_ref.cpp"}};
    for (const auto& [program, source] : programs) {
        ASSERT_EQ(0, WEXITSTATUS(std::system((program + " --help > status_help.txt").c_str())));
        const std::string help = slurp("status_help.txt"), code = slurp(source);
        const std::regex option("opt(?:ion)? == \"(-[-a-z]+)\"");
        int options = 0;
        for (auto it = std::sregex_iterator(code.begin(), code.end(), option);
             it != std::sregex_iterator(); ++it, ++options)
            EXPECT_TRUE(contains(help, (*it)[1].str())) << program << ": " << (*it)[1].str();
        EXPECT_GT(options, 8) << source;
        EXPECT_TRUE(contains(help, "Exit status: 0 ")) << program;
        EXPECT_TRUE(contains(help, "2 bad input or configuration")) << program;
    }
    ASSERT_EQ(0, WEXITSTATUS(std::system((kSim + " --help > status_help.txt").c_str())));
    for (const char* code :
         {" 3 unsustainable or stalled", " 4 a figure moved", "6 degraded", "130/143/129"})
        EXPECT_TRUE(contains(slurp("status_help.txt"), code)) << code;
}

// docs/parameters.md lists exactly what --list-params prints with the defaults.
TEST(Options, ParametersDocIsTheListParamsOutput) {
    ASSERT_EQ(0, WEXITSTATUS(std::system((kSim + " --list-params > status_doc.txt").c_str())));
    const std::string doc = slurp(BINOFEAT_SOURCE_DIR "/docs/parameters.md");
    const std::size_t open = doc.find("```\n"), close = doc.rfind("```");
    ASSERT_NE(std::string::npos, open);
    ASSERT_LT(open, close);
    EXPECT_EQ(slurp("status_doc.txt"), doc.substr(open + 4, close - open - 4))
        << "regenerate docs/parameters.md's list with build/binofeat-sim --list-params";
}

// --figures and --tolerance make a baseline of chosen figures: fps and latency at 1 % pass a
// run that halves the Ethernet rate and fail (exit 4) one with a single match core at threshold
// 5. Without --write-baseline they are refused.
TEST(Options, BaselineOfChosenFiguresWithATolerance) {
    std::system("rm -f status_baseline.json");
    ASSERT_EQ(0, sim("status_base", kPaper + "--write-baseline status_baseline.json --figures "
                                             "'fps,latency_cycles.*' --tolerance '*=0.01'"))
        << slurp("status_base.err");
    const json base = json::parse(slurp("status_baseline.json"));
    EXPECT_TRUE(base["figures"].contains("fps"));
    EXPECT_TRUE(base["figures"].contains("latency_cycles.p99"));
    EXPECT_FALSE(base["figures"].contains("simulated_cycles"));
    EXPECT_EQ(0.01, base["figures"]["fps"]["tolerance"]);
    EXPECT_EQ(0, sim("status_base_eth", kPaper + "--set eth.rate_mbps=500 --baseline "
                                                 "status_baseline.json"))
        << slurp("status_base_eth.err");
    EXPECT_EQ(4,
              sim("status_base_me", kPaper + "--set me.cores=1 --set algo.threshold=5 --baseline "
                                             "status_baseline.json"));
    EXPECT_TRUE(contains(slurp("status_base_me.out"), "MOVED"));
    std::string err;
    EXPECT_EQ(2, binofeat::test::run_program(kSim, "--figures fps", &err));
    EXPECT_EQ("binofeat-sim: error: --figures and --tolerance need --write-baseline", err);
    EXPECT_EQ(2, binofeat::test::run_program(kSim, "--tolerance '*=0.01'", &err));
}

// Progress: a terminal gets the rewritten line; anything else plain lines, no carriage return.
TEST(Options, ProgressToAPipeHasNoCarriageReturns) {
    std::system("rm -rf status_progress");
    ASSERT_EQ(0, WEXITSTATUS(std::system((kSim + " " + kPaper +
                                          "--frames 3 --out status_progress >/dev/null "
                                          "2>status_progress.err")
                                             .c_str())));
    EXPECT_FALSE(contains(slurp("status_progress.err"), "\r"));
    // Under a pseudo-terminal (script(1)) the line is rewritten and cleared at the end.
    if (std::system("command -v script >/dev/null") != 0) GTEST_SKIP() << "no script(1)";
    std::system("rm -rf status_progress_tty");
    ASSERT_EQ(0, WEXITSTATUS(std::system(("script -qec \"" + kSim + " " + kPaper +
                                          "--frames 20 --out status_progress_tty >/dev/null\" "
                                          "/dev/null >status_progress_tty.txt")
                                             .c_str())));
    const std::string tty = slurp("status_progress_tty.txt");
    EXPECT_TRUE(contains(tty, "\rbinofeat-sim: ")) << tty;
    EXPECT_TRUE(contains(tty, "frames done")) << tty;
}

}  // namespace
