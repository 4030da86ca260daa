// The RTL co-simulation (<block>.implementation=rtl, docs/rtl.md): the verilated match executor
// or feature extractor (or both) drives the SoC and the TLM model runs beside it. The outputs
// and the per-frame figures are those of the TLM run, and every event (a frame's start, result
// words and end-of-frame words; key-point records and section closes) comes in the cycle the
// TLM model gives it (cosim.<block>.max_cycle_difference = 0), in extractor-bound and
// matcher-bound regimes, at 160x120 and 320x240, with one and two extractors; an extra register
// stage in either RTL is caught.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "program.hpp"

using binofeat::test::run_program;
using binofeat::test::slurp;
using nlohmann::json;

namespace {

const std::string kSim = BINOFEAT_BINARY_DIR "/binofeat-sim";
const std::string kSmall = " --set soc.width=160 --set soc.height=120";
const std::string kMedium = " --set soc.width=320 --set soc.height=240";

json run(const std::string& dir, const std::string& args) {
    std::system(("rm -rf " + dir).c_str());
    std::string err;
    EXPECT_EQ(0, run_program(kSim, "--quiet --out " + dir + " " + args, &err)) << args << err;
    const std::string text = slurp(dir + "/stats.json");
    return text.empty() ? json() : json::parse(text);
}

// The RTL run (of `blocks`: "me", "fe" or both) against the TLM run of the same arguments; the
// whole stats.json of the RTL run.
json expect_same(const std::string& name, const std::string& args,
                 const std::vector<std::string>& blocks = {"match_executor"}) {
    const json tlm = run(name + "_tlm", args);
    std::string rtl_args = args;
    for (const std::string& b : blocks) rtl_args += " --set " + b + ".implementation=rtl";
    const json rtl = run(name + "_rtl", rtl_args);
    json cosim;
    for (const std::string& b : blocks) {
        cosim = rtl["cosim"][b];
        EXPECT_EQ(0, cosim["max_cycle_difference"].get<int>()) << b << args << cosim.dump();
    }
    EXPECT_EQ(0, cosim["max_cycle_difference"].get<int>()) << args << "\n" << cosim.dump();
    EXPECT_TRUE(cosim["first_difference"].is_null()) << args << "\n" << cosim.dump();
    EXPECT_EQ(0, cosim["unmatched_events"].get<int>()) << args;
    EXPECT_GE(cosim["frames_compared"].get<int>(), 3) << args;
    EXPECT_GT(cosim["events_compared"].get<int>(), 3 * cosim["frames_compared"].get<int>())
        << args << ": a frame is a start, its words and its end";
    EXPECT_FALSE(tlm.contains("cosim"));
    EXPECT_EQ(tlm["frames"], rtl["frames"]) << args;
    EXPECT_EQ(tlm["stages"]["match_executor"], rtl["stages"]["match_executor"]) << args;
    for (const char* file : {"features.csv", "matches.csv", "ethernet.pcap"})
        EXPECT_EQ(slurp(name + "_tlm/" + file), slurp(name + "_rtl/" + file)) << file << args;
    return rtl;
}

}  // namespace

TEST(Cosim, ExtractorBound) {
    const json js = expect_same("cosim_fe", "--frames 4" + kSmall);
    EXPECT_EQ("feature_extractor", js["bottleneck"]);
    expect_same("cosim_fe_medium", "--frames 3" + kMedium);
}

// One core and many key points: the match FSM sets the pace (its busy share near 1) and
// TRANSPORT meets a Tx FIFO of two words.
TEST(Cosim, MatcherBound) {
    const json js = expect_same(
        "cosim_me",
        "--frames 3 --set me.cores=1 --set algo.threshold=1 --set tx_fifo.depth=2" + kMedium);
    EXPECT_GT(js["stages"]["match_executor"]["window_utilisation"].get<double>(), 0.9);
    expect_same("cosim_me_small", "--frames 4 --set me.cores=1 --set algo.threshold=5" + kSmall);
}

TEST(Cosim, TwoExtractorsAndTheCheckVariants) {
    expect_same("cosim_fe2", "--frames 3 --set fe.count=2" + kSmall);
    expect_same("cosim_variants",
                "--frames 3 --set me.cores=1 --set fe.count=2 --set "
                "algo.left_right=true --set algo.ratio_percent=90" +
                    kMedium);
}

// The comparison can fail: the RTL verilated with one more distance register sends every result
// a cycle later per iteration, and the results themselves stay the same.
TEST(Cosim, AnExtraRegisterStageIsCaught) {
    const std::string args = "--frames 3 --set me.cores=1 --set algo.threshold=5" + kSmall;
    const json tlm = run("cosim_stage_tlm", args);
    const json rtl = run("cosim_stage_rtl", args +
                                                " --set me.implementation=rtl --set "
                                                "me.rtl_injected_stage=true");
    const json& cosim = rtl["cosim"]["match_executor"];
    EXPECT_GT(cosim["max_cycle_difference"].get<int>(), 0) << cosim.dump();
    const std::string first = cosim["first_difference"].get<std::string>();
    EXPECT_NE(first.find("of frame 0: RTL frame 0 word"), std::string::npos) << first;
    EXPECT_NE(tlm["frames"], rtl["frames"]);
    EXPECT_EQ(slurp("cosim_stage_tlm/matches.csv"), slurp("cosim_stage_rtl/matches.csv"));
}

TEST(Cosim, ARunWithoutItsVerilatedModelIsRefused) {
    std::string err;
    EXPECT_EQ(2, run_program(kSim,
                             "--quiet --out cosim_refused --set me.implementation=rtl "
                             "--set me.cores=3" +
                                 kSmall,
                             &err));
    EXPECT_NE(err.find("no verilated match executor with cores 3"), std::string::npos) << err;
    EXPECT_NE(err.find("this build has: cores 8"), std::string::npos) << err;
    EXPECT_EQ(2, run_program(kSim,
                             "--quiet --out cosim_refused --set me.implementation=rtl "
                             "--set soc.check_mode=true" +
                                 kSmall,
                             &err));
    EXPECT_NE(err.find("run them apart"), std::string::npos) << err;
    EXPECT_EQ(2, run_program(
                     kSim, "--quiet --out cosim_refused --set me.rtl_injected_stage=true" + kSmall,
                     &err));
    EXPECT_NE(err.find("needs match_executor.implementation=rtl"), std::string::npos) << err;
    // The RTL's records have the paper's 10-bit coordinates, in either block.
    for (const char* block : {"match_executor", "feature_extractor"}) {
        EXPECT_EQ(2, run_program(kSim,
                                 "--quiet --out cosim_refused --set " + std::string(block) +
                                     ".implementation=rtl --set soc.coordinate_bits=11" + kSmall,
                                 &err));
        EXPECT_EQ("binofeat-sim: error: " + std::string(block) +
                      ".implementation=rtl: the RTL's records have 10-bit coordinates, not "
                      "soc.coordinate_bits=11 (every verilated " +
                      (block[0] == 'm' ? "match executor" : "feature extractor") +
                      " of cmake/rtl_models.cmake has them)",
                  err);
    }
}

// The extractor's RTL: every record and section close in the TLM model's cycle, one and two
// extractors, extractor-bound and matcher-bound (the extractor waits for free sections), and
// with the match executor's RTL beside it.
TEST(Cosim, FeatureExtractor) {
    const std::vector<std::string> fe = {"feature_extractor"};
    expect_same("cosim_rtl_fe", "--frames 4" + kSmall, fe);
    expect_same("cosim_rtl_fe2", "--frames 3 --set fe.count=2" + kSmall, fe);
    expect_same("cosim_rtl_fe_medium", "--frames 3 --set algo.threshold=20" + kMedium, fe);
    const json js = expect_same("cosim_rtl_fe_me",
                                "--frames 3 --set me.cores=1 --set algo.threshold=1" + kMedium, fe);
    EXPECT_GT(js["cosim"]["feature_extractor"]["events_compared"].get<int>(), 1000);
    expect_same("cosim_rtl_both", "--frames 3 --set fe.count=2" + kSmall,
                {"feature_extractor", "match_executor"});
}

TEST(Cosim, AnExtraRegisterStageInTheExtractorIsCaught) {
    const std::string args = "--frames 2" + kSmall;
    run("cosim_fe_stage_tlm", args);
    const json rtl = run("cosim_fe_stage_rtl", args +
                                                   " --set fe.implementation=rtl --set "
                                                   "fe.rtl_injected_stage=true");
    const json& cosim = rtl["cosim"]["feature_extractor"];
    EXPECT_EQ(1, cosim["max_cycle_difference"].get<int>()) << cosim.dump();
    EXPECT_NE(cosim["first_difference"].get<std::string>().find("of frame 0: RTL frame 0 word"),
              std::string::npos)
        << cosim.dump();
    EXPECT_EQ(slurp("cosim_fe_stage_tlm/matches.csv"), slurp("cosim_fe_stage_rtl/matches.csv"));
    std::string err;
    EXPECT_EQ(2, run_program(kSim,
                             "--quiet --out cosim_refused --set fe.implementation=rtl "
                             "--set soc.width=200 --set soc.height=100",
                             &err));
    EXPECT_NE(err.find("no verilated feature extractor for 200x100"), std::string::npos) << err;
    EXPECT_EQ(2, run_program(kSim,
                             "--quiet --out cosim_refused --set fe.implementation=rtl "
                             "--set algo.datapath=float" +
                                 kSmall,
                             &err));
    EXPECT_NE(err.find("the default fixed-point datapath"), std::string::npos) << err;
}
