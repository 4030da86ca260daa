// The cycle-stepped check mode (one stream beat per transaction, one wait per matcher cycle)
// and the default mode (a line per transaction) give the same start and end cycle for every
// stage of every frame, and the same results; turning the VCD on changes no figure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "program.hpp"

using binofeat::test::slurp;

namespace {

const std::string kSim = BINOFEAT_BINARY_DIR "/binofeat-sim";

// The per-frame records of stats.json (cycles of every stage, latency, counts) and the busy
// share of the blocks that record their work as it happens, over the measurement window (the
// busy totals differ by the work in flight when the run stops, which each mode cuts at a
// different grain; DDR bursts are recorded when they are granted, ahead of time).
std::string frames_of(const std::string& dir) {
    const std::string text = slurp(dir + "/stats.json");
    EXPECT_FALSE(text.empty()) << dir;
    if (text.empty()) return "";
    const nlohmann::json js = nlohmann::json::parse(text);
    nlohmann::json busy;
    for (const char* b :
         {"rectifier", "feature_extractor", "match_executor", "dma", "arm", "ethernet"})
        busy[b] = std::round(js["stages"][b]["window_utilisation"].get<double>() * 1e4);
    return js["frames"].dump(1) + busy.dump(1);
}

void run(const std::string& dir, const std::string& args) {
    std::system(("rm -rf " + dir).c_str());
    ASSERT_EQ(
        0, std::system((kSim + " --quiet --out " + dir + " " + args + " >/dev/null 2>&1").c_str()))
        << args;
}

void expect_same(const std::string& name, const std::string& args) {
    run(name + "_line", args);
    run(name + "_beat", args + " --set soc.check_mode=true");
    const std::string a = frames_of(name + "_line"), b = frames_of(name + "_beat");
    EXPECT_GT(a.size(), 200u);
    EXPECT_EQ(a, b) << args;
    EXPECT_EQ(slurp(name + "_line/features.csv"), slurp(name + "_beat/features.csv"));
    EXPECT_EQ(slurp(name + "_line/matches.csv"), slurp(name + "_beat/matches.csv"));
}

const std::string kSmall = "--frames 4 --set soc.width=160 --set soc.height=120 ";

}  // namespace

TEST(CheckMode, ExtractorBound) {
    expect_same("cm_fe", kSmall);
}

TEST(CheckMode, MatcherBoundWithOneCore) {
    expect_same("cm_me", kSmall + "--set me.cores=1 --set algo.threshold=20");
}

TEST(CheckMode, StarvedDdrWithRectification) {
    // 640x480 with a real rectification map: the DDR, shared by both captures and the
    // rectifier, sets the pace.
    expect_same(
        "cm_ddr",
        "--frames 4 --set camera.pclk_mhz=24 --set ddr.model=ideal --set ddr.bytes_per_cycle=0.6 "
        "--set rect.calib=" BINOFEAT_SOURCE_DIR "/configs/opencv_stereo_calib.yml");
}

TEST(CheckMode, Ddr3PortBound) {
    // The Zynq memory path with 8-bit HP ports: the rectifier's port sets the pace.
    expect_same("cm_ddr3", "--frames 4 --config " BINOFEAT_SOURCE_DIR
                           "/configs/paper.cfg --set ddr.beat_bytes=1");
}

// The comparison can fail: one cycle added to the twin's match FSM per frame is seen in the
// match executor's stage of the very first frame, and in nothing that is not timing.
TEST(CheckMode, AOneCycleFaultInTheTwinIsCaught) {
    const std::string args = kSmall + "--set me.cores=1 --set algo.threshold=20";
    run("cm_fault_line", args);
    run("cm_fault_beat", args + " --set soc.check_mode=true --set soc.check_inject_cycles=1");
    EXPECT_NE(frames_of("cm_fault_line"), frames_of("cm_fault_beat"));
    const nlohmann::json a = nlohmann::json::parse(slurp("cm_fault_line/stats.json")),
                         b = nlohmann::json::parse(slurp("cm_fault_beat/stats.json"));
    const auto end = [](const nlohmann::json& js) {
        return js["frames"][0]["stages"]["match_executor"]["end"].get<long>();
    };
    EXPECT_EQ(end(a) + 1, end(b));
    EXPECT_EQ(slurp("cm_fault_line/matches.csv"), slurp("cm_fault_beat/matches.csv"));
}

TEST(CheckMode, LeftRightCheckAndTwoExtractorsOnANarrowPort) {
    // The left-right check's reverse pass, one core; and two extractors sharing an 8-bit HP
    // port (engines competing for slots and for the memory in the same cycles).
    expect_same("cm_lr",
                kSmall + "--set algo.left_right=true --set me.cores=1 --set algo.ratio_percent=90");
    expect_same("cm_fe2", "--frames 4 --config " BINOFEAT_SOURCE_DIR
                          "/configs/paper.cfg --set fe.count=2 --set ddr.beat_bytes=1");
}

// The LUT in DDR with two extractors: both lanes' row readers and LUT engines compete on the
// rectifier's port in the same cycles. Same-round reads of one port take its read channel in
// the round's order, not in the order the kernel resumes them (docs/ddr.md, "Controller
// order"): the two modes agree to the cycle. (With a LUT FIFO of one row a residue remains:
// docs/timing.md.)
TEST(CheckMode, LutInDdrWithTwoExtractors) {
    expect_same(
        "cm_lut_fe2",
        "--frames 3 --set feature_extractor.count=2 --set rectifier.calib=" BINOFEAT_SOURCE_DIR
        "/configs/opencv_stereo_calib.yml");
}

TEST(CheckMode, MonocularCameraBound) {
    expect_same("cm_mono", kSmall + "--set soc.mode=monocular --set camera.fps=500");
}

TEST(Vcd, TracingChangesNoFigure) {
    run("vcd_off", kSmall);
    run("vcd_on", kSmall + "--vcd");
    EXPECT_EQ(frames_of("vcd_off"), frames_of("vcd_on"));
    const std::string vcd = slurp("vcd_on/trace.vcd");
    for (const char* sig :
         {"fsm_state", "line_buffer_rows", "section0_records", "busy", "irq", "tx", "vsync"}) {
        EXPECT_NE(std::string::npos, vcd.find(std::string(" ") + sig + " $end")) << sig;
    }
    if (std::system("command -v vcd2fst >/dev/null 2>&1") == 0) {
        EXPECT_EQ(0, std::system("vcd2fst vcd_on/trace.vcd vcd_on/trace.fst >/dev/null 2>&1"));
    }
}

TEST(Vcd, WindowAndBlockFilter) {
    run("vcd_win",
        kSmall + "--vcd --vcd-blocks match_executor,dma --vcd-start 100000 --vcd-end 200000");
    const std::string vcd = slurp("vcd_win/trace.vcd");
    EXPECT_NE(std::string::npos, vcd.find("fsm_state"));
    EXPECT_EQ(std::string::npos, vcd.find("vsync")) << "camera filtered out";
    EXPECT_EQ(std::string::npos, vcd.find("\n#2000000001")) << "nothing after the window";
    EXPECT_NE(std::string::npos, vcd.find("#1000000000\n"))
        << "starts at cycle 100000 (10 ns cycles, ps)";
}

TEST(Vcd, FrameWindowStartsAtTheFramesFirstEvent) {
    run("vcd_frames", kSmall + "--vcd --vcd-frames 2:2");
    const nlohmann::json js = nlohmann::json::parse(slurp("vcd_frames/stats.json"));
    const std::string vcd = slurp("vcd_frames/trace.vcd");
    const auto dump = vcd.find("\n#");
    ASSERT_NE(std::string::npos, dump);
    const double first_ps = std::stod(vcd.substr(dump + 2));
    // Frame 2's first pixel, in PL cycles of 10 ns.
    const double first_cycle = js["frames"][2]["first_pixel_cycle"];
    EXPECT_NEAR(first_cycle * 10000, first_ps, 10000);
}
