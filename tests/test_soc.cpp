// The SoC model end to end through binofeat-sim: its features and matches equal binofeat-ref's
// on the same frames, byte for byte; the fps, the bottleneck and the steady-state verdict are
// what the hardware does, wherever the design point is; a run that cannot keep up still
// reports; nothing is lost without a counter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "program.hpp"

using binofeat::test::slurp;
using nlohmann::json;

namespace {

const std::string kSim = BINOFEAT_BINARY_DIR "/binofeat-sim";
const std::string kRef = BINOFEAT_BINARY_DIR "/binofeat-ref";
const std::string kData = BINOFEAT_DATA;
const std::string kPaper = "--config " BINOFEAT_SOURCE_DIR "/configs/paper.cfg ";

// Runs binofeat-sim into `dir`; returns its exit status.
int sim(const std::string& dir, const std::string& args) {
    std::system(("rm -rf " + dir).c_str());
    const int rc = std::system(
        (kSim + " --quiet --out " + dir + " " + args + " >/dev/null 2>" + dir + ".err").c_str());
    return WEXITSTATUS(rc);
}

json stats(const std::string& dir) {
    const std::string text = slurp(dir + "/stats.json");
    return text.empty() ? json() : json::parse(text);
}

// Runs and returns stats.json, expecting success.
json run(const std::string& dir, const std::string& args) {
    EXPECT_EQ(0, sim(dir, args)) << args << ": " << slurp(dir + ".err");
    return stats(dir);
}

double fps(const std::string& dir, const std::string& args) {
    return run(dir, "--frames 6 " + args)["fps"].get<double>();
}

// The rate at which frames left the MAC over the run's second half, from frames[].
double exit_rate(const json& js) {
    std::vector<double> done;
    for (const json& f : js["frames"])
        if (f["done"].get<bool>()) done.push_back(f["done_cycle"].get<double>());
    const std::size_t first = done.size() / 2;
    return 1e8 * static_cast<double>(done.size() - 1 - first) / (done.back() - done[first]);
}

std::string files(const std::string& side, int from, int to) {
    std::string s;
    for (int i = from; i <= to; ++i)
        s += " " + kData + "/" + side + (i < 10 ? "0" : "") + std::to_string(i) + ".jpg";
    return s;
}

}  // namespace

TEST(Soc, FeaturesAndMatchesEqualTheReference) {
    const std::string in = "--left" + files("left", 1, 3) + " --right" + files("right", 1, 3);
    const json js = run("sim_eq", in);
    ASSERT_EQ(0, std::system((kRef + " " + in + " --out ref_eq >/dev/null").c_str()));
    const std::string sf = slurp("sim_eq/features.csv"), rf = slurp("ref_eq/features.csv");
    EXPECT_GT(std::count(rf.begin(), rf.end(), '\n'), 1000);
    EXPECT_EQ(rf, sf);
    const std::string sm = slurp("sim_eq/matches.csv"), rm = slurp("ref_eq/matches.csv");
    EXPECT_GT(std::count(rm.begin(), rm.end(), '\n'), 100);
    EXPECT_EQ(rm, sm);
    // The reference drops the same records a full section drops (the default 1024 records are
    // a few short for these images): the run lost them, and says so.
    const json summary = json::parse(slurp("ref_eq/summary.json"));
    std::uint64_t dropped = 0;
    for (const json& f : summary["frames"])
        dropped += f["dropped_left"].get<std::uint64_t>() + f["dropped_right"].get<std::uint64_t>();
    EXPECT_GT(dropped, 0u);
    EXPECT_EQ(dropped, js["drops"]["records"].get<std::uint64_t>());
    EXPECT_EQ("degraded", js["status"]);
    EXPECT_NE(std::string::npos,
              js["reason"].get<std::string>().find(std::to_string(dropped) + " key-point records"))
        << js["reason"];
    EXPECT_EQ(3, js["frames_processed"]);
}

// With the shipped calibration: the rectification block's output is the reference remap, so
// the features and matches still agree byte for byte.
TEST(Soc, RectifiedFeaturesAndMatchesEqualTheReference) {
    const std::string calib = BINOFEAT_SOURCE_DIR "/configs/opencv_stereo_calib.yml";
    const std::string in = "--left" + files("left", 5, 6) + " --right" + files("right", 5, 6);
    run("sim_rect", "--set rect.calib=" + calib + " " + in);
    ASSERT_EQ(0,
              std::system(
                  (kRef + " --calib " + calib + " " + in + " --out ref_rect >/dev/null").c_str()));
    EXPECT_EQ(slurp("ref_rect/features.csv"), slurp("sim_rect/features.csv"));
    const std::string m = slurp("ref_rect/matches.csv");
    EXPECT_GT(std::count(m.begin(), m.end(), '\n'), 50);
    EXPECT_EQ(m, slurp("sim_rect/matches.csv"));
}

TEST(Soc, PaperPresetsGiveThePaperFiguresWithARealSensor) {
    const json bi = run("soc_bi", kPaper + "--frames 10");
    EXPECT_GE(bi["fps"].get<double>(), 162.0);
    EXPECT_LE(bi["fps"].get<double>(), 162.8);
    EXPECT_EQ("feature_extractor", bi["bottleneck"]);
    EXPECT_TRUE(bi["steady_state"].get<bool>()) << bi["not_steady_because"];
    EXPECT_LE(bi["config"]["camera.pclk_mhz"].get<double>(), 100.0);
    EXPECT_EQ(0, bi["drops"]["camera_frames_no_bank"]);
    const json mono =
        run("soc_mono", "--frames 10 --config " BINOFEAT_SOURCE_DIR "/configs/paper_mono.cfg");
    EXPECT_GE(mono["fps"].get<double>(), 325.0);
    EXPECT_LE(mono["fps"].get<double>(), 325.6);
    EXPECT_LE(mono["config"]["camera.pclk_mhz"].get<double>(), 100.0);
}

// Files are processed once each, in order, none dropped, at the processing rate.
TEST(Soc, PaperPresetProcessesEveryInputPairInOrder) {
    const std::string in = "--left" + files("left", 1, 5) + " --right" + files("right", 1, 5);
    const json js = run("soc_files", kPaper + in);
    EXPECT_LE(js["config"]["camera.pclk_mhz"].get<double>(), 100.0);
    ASSERT_EQ(0, std::system((kRef + " " + in + " --out ref_files >/dev/null").c_str()));
    EXPECT_EQ(slurp("ref_files/features.csv"), slurp("soc_files/features.csv"));
    EXPECT_EQ(slurp("ref_files/matches.csv"), slurp("soc_files/matches.csv"));
    ASSERT_EQ(5u, js["frames"].size());
    for (int k = 0; k < 5; ++k) EXPECT_EQ(k, js["frames"][k]["camera_frame"]) << k;
    for (const auto& [kind, n] : js["drops"].items()) {
        if (kind != "records") {
            EXPECT_EQ(0, n.get<int>()) << kind;
        }
    }
    EXPECT_GE(js["fps"].get<double>(), 162.0);
    EXPECT_LE(js["fps"].get<double>(), 162.8);
    EXPECT_NE(std::string::npos, js["reason"].get<std::string>().find("input exhausted"));
}

TEST(Soc, FiguresMoveAsTheHardwareWould) {
    // 320x240 with a sensor fast enough for 1290 fps.
    const std::string small = "--set soc.width=320 --set soc.height=240 ";
    const double full = fps("soc_full", "");
    const double base = fps("soc_base", small);
    EXPECT_NEAR(4.0, base / full, 0.02) << "a quarter of the pixels, extractor-bound";
    EXPECT_NEAR(0.5, fps("soc_half", small + "--set soc.pl_clock_mhz=50") / base, 0.005)
        << "half clock";
    const json cam = run("soc_cam60", "--frames 6 " + small + "--set camera.fps=60");
    EXPECT_NEAR(60.0, cam["fps"].get<double>(), 0.1) << "camera-bound";
    EXPECT_EQ("camera_L", cam["bottleneck"]);
    EXPECT_NEAR(1e8 / (2.0 * 64 * 64),
                fps("soc_64", "--set soc.width=64 --set soc.height=64 --set camera.exposure_us=0"),
                1)
        << "the smallest images still run at one pixel per clock";
    // With the default 100 us exposure, longer than the 62 us frame period, the sensor exposes
    // one frame at a time (docs/timing.md, "Camera"): at most one frame per 100 us, below the
    // 12,207 frames/s the pixels allow, and the frame buffers wait for it.
    const json tiny = run("soc_64x", "--frames 6 --set soc.width=64 --set soc.height=64");
    EXPECT_LT(tiny["fps"].get<double>(), 1e6 / 100.0);
    EXPECT_EQ("frame_buffers", tiny["bottleneck"]);
    // A sensor that cannot expose during its readout adds the readout to every frame.
    const json serial = run("soc_64s",
                            "--frames 6 --set soc.width=64 --set soc.height=64 "
                            "--set camera.overlapped_exposure=false");
    EXPECT_LT(serial["fps"].get<double>(), 0.8 * tiny["fps"].get<double>());
    // A starved DDR: the capture FIFOs hold a frame so that capture survives, and the DDR,
    // which captures and rectifier share, sets the pace.
    const json ddr =
        run("soc_ddr",
            "--frames 6 " + small +
                "--set ddr.model=ideal --set ddr.bytes_per_cycle=0.3 --set capture.fifo_lines=240");
    EXPECT_LT(ddr["fps"].get<double>(), base * 0.5);
    EXPECT_GT(ddr["ddr"]["utilisation"].get<double>(), 0.9);
    EXPECT_EQ("ddr", ddr["bottleneck"]);
}

// A bottleneck downstream of the extractor sets the fps and is named; a short run of a
// system whose queues are still filling says so.
TEST(Soc, DownstreamBottlenecksAreMeasuredWhereResultsLeave) {
    struct Case {
        const char* args;
        const char* bottleneck;
    };
    for (const Case c :
         {Case{"--set eth.rate_mbps=10 --set algo.threshold=5 --frames 12", "ethernet"},
          Case{"--set arm.per_result_cycles=10000 --frames 14", "arm"}}) {
        const json js = run("soc_down", kPaper + c.args);
        const double f = js["fps"].get<double>();
        EXPECT_NEAR(exit_rate(js), f, 0.02 * f) << c.args;
        EXPECT_LT(f, 150.0) << c.args;
        EXPECT_EQ(c.bottleneck, js["bottleneck"]) << c.args;
        EXPECT_FALSE(js["steady_state"].get<bool>()) << c.args;
        EXPECT_FALSE(js["not_steady_because"].empty()) << c.args;
    }
    const json me = run("soc_me", kPaper + "--set me.cores=1 --set algo.threshold=5 --frames 8");
    EXPECT_EQ("match_executor", me["bottleneck"]);
    const double util = me["stages"]["match_executor"]["window_utilisation"].get<double>();
    EXPECT_GT(util, 0.98);
    EXPECT_GT(me["stages"]["feature_extractor"]["stalled_cycles"]["multi_buffer"].get<double>(), 0);
}

// --frames auto runs until the figures converge; a downstream bottleneck converges once the
// back-pressure reaches the cameras, which trigger mode lets happen without losing frames.
TEST(Soc, FramesAutoRunsUntilSteady) {
    const json js = run("soc_auto", kPaper +
                                        "--frames auto --set eth.rate_mbps=10 "
                                        "--set algo.threshold=5");
    EXPECT_TRUE(js["steady_state"].get<bool>()) << js["not_steady_because"];
    EXPECT_GE(js["frames_processed"].get<int>(), 8);
    EXPECT_NE(std::string::npos, js["reason"].get<std::string>().find("steady state"));
    EXPECT_EQ("ethernet", js["bottleneck"]);
    EXPECT_NEAR(exit_rate(js), js["fps"].get<double>(), 0.02 * js["fps"].get<double>());
}

// One match-core group and full sections: the matcher is the bottleneck, and every frame's
// matching takes exactly the FSM's documented cycles (docs/timing.md), summed over iterations:
// LOAD g + RUNNING (max(|RR|, |RP|) + core_latency) + TRANSPORT (g x enabled kinds) + CLEAR.
TEST(Soc, OneMatchCoreFollowsTheFsmCycleByCycle) {
    const json js = run("soc_me1", "--frames 6 --set me.cores=1 --set algo.threshold=5");
    const json& frames = js["frames"];
    ASSERT_GE(frames.size(), 6u);
    const double latency = 2, clear = 1;  // me.core_latency, me.clear_cycles defaults
    double sum = 0;
    for (std::size_t k = 0; k < 6; ++k) {
        const double nl = frames[k]["features_L"], nr = frames[k]["features_R"];
        const double np = k > 0 ? frames[k - 1]["features_L"].get<double>() : 0;
        const double kinds = k > 0 ? 2 : 1;
        const double expected = nl * (1 + std::max(nr, np) + latency + kinds + clear);
        const json& m = frames[k]["stages"]["match_executor"];
        EXPECT_EQ(expected, m["end"].get<double>() - m["start"].get<double>()) << "frame " << k;
        if (k >= 3) sum += expected;
    }
    EXPECT_GT(frames[2]["features_L"].get<int>(), 1000) << "sections nearly full";
    EXPECT_NEAR(1e8 / (sum / 3), js["fps"].get<double>(), js["fps"].get<double>() * 0.01)
        << "fps follows the FSM";
    EXPECT_EQ("match_executor", js["bottleneck"]);
}

// A configuration that cannot keep up writes what it measured, with a status, and exits 3.
TEST(Soc, ARunThatCannotKeepUpStillReports) {
    EXPECT_EQ(3, sim("soc_slow_ddr", kPaper + "--set ddr.model=ideal --set ddr.bytes_per_cycle=1"));
    const json js = stats("soc_slow_ddr");
    ASSERT_TRUE(js.is_object());
    EXPECT_EQ("unsustainable", js["status"]);
    EXPECT_FALSE(js["reason"].get<std::string>().empty());
    EXPECT_GT(js["drops"]["camera_frames_overflow"].get<int>(), 0);
    EXPECT_GT(js["drops"]["capture_lost_lines"].get<int>(), 0);
    const std::string err = slurp("soc_slow_ddr.err");
    EXPECT_NE(std::string::npos, err.find("unsustainable")) << err;
    // A PL clock far too slow for the cameras stops in the same way, after a few lost frames.
    EXPECT_EQ(3, sim("soc_slow_pl", "--set soc.pl_clock_mhz=1"));
    EXPECT_EQ("unsustainable", stats("soc_slow_pl")["status"]);
}

// Lost capture lines count every line the aborted frame did not write.
TEST(Soc, LostLinesCountEveryUnwrittenLine) {
    EXPECT_EQ(3, sim("soc_lost", kPaper + "--set ddr.model=ideal --set ddr.bytes_per_cycle=1"));
    const json js = stats("soc_lost");
    const double frames = js["drops"]["camera_frames_overflow"];
    const double lines = js["drops"]["capture_lost_lines"];
    const double written_max = frames * 2 * 480;  // both cameras
    EXPECT_GT(lines, frames * 2 * 100) << "more than the first line of each frame";
    EXPECT_LE(lines, written_max);
}

// The result ring is never overwritten before the ARM has read it: a small ring stalls the DMA
// (back-pressure) and the matches stay the reference's; a ring smaller than one frame's
// results loses the excess, counted, and sends no duplicates.
TEST(Soc, ResultRingBackPressureAndCountedLoss) {
    const std::string in = "--left" + files("left", 1, 3) + " --right" + files("right", 1, 3);
    ASSERT_EQ(0, std::system((kRef + " " + in + " --out ref_ring >/dev/null").c_str()));
    const std::string ref = slurp("ref_ring/matches.csv");
    const json js =
        run("soc_ring", in + " --set dma.ring_bytes=8192 --set arm.per_result_cycles=10000");
    EXPECT_EQ(ref, slurp("soc_ring/matches.csv"));
    EXPECT_GT(js["stages"]["dma"]["stalled_cycles"]["result_ring"].get<double>(), 0);
    const json small = run("soc_ring_small", in + " --set dma.ring_bytes=1024");
    const double dropped = small["drops"]["results"];
    EXPECT_GT(dropped, 0);
    std::istringstream rs(ref), ss(slurp("soc_ring_small/matches.csv"));
    std::multiset<std::string> want, got;
    for (std::string l; std::getline(rs, l);) want.insert(l);
    for (std::string l; std::getline(ss, l);) got.insert(l);
    EXPECT_EQ(want.size(), got.size() + static_cast<std::size_t>(dropped));
    for (const std::string& l : got) {
        EXPECT_EQ(1u, got.count(l)) << "duplicate: " << l;
        EXPECT_EQ(1u, want.count(l)) << "not a reference match: " << l;
    }
}

// Free-running sensors a little faster than the processing (60 MHz, 186 fps) lose frames at the
// banks (counted) and the two banks alias the rate; a third bank restores it, and with three
// banks overwriting the oldest waiting frame keeps the freshest one and shortens latency.
TEST(Soc, FreeRunningCamerasAndFrameBufferPolicies) {
    const std::string fr =
        kPaper + "--frames 16 --set camera.mode=free_running --set camera.pclk_mhz=60 ";
    const json two = run("soc_free", fr);
    EXPECT_GT(two["drops"]["camera_frames_no_bank"].get<int>(), 0);
    EXPECT_LT(two["fps"].get<double>(), 150.0) << "the two banks alias the camera's rate";
    const json three = run("soc_three", fr + "--set frame_buffers.banks=3");
    EXPECT_GT(three["fps"].get<double>(), 162.0);
    const json over = run("soc_over", fr + "--set frame_buffers.banks=3 "
                                           "--set frame_buffers.policy=overwrite_oldest");
    EXPECT_GT(over["drops"]["camera_frames_overwritten"].get<int>(), 0);
    EXPECT_GT(over["fps"].get<double>(), 162.0);
    EXPECT_LT(over["latency_cycles"]["p50"].get<double>(),
              three["latency_cycles"]["p50"].get<double>());
}

// A frame still in flight when the run ends has no done cycle and no latency (null, not 0).
TEST(Soc, InFlightFramesAreMarked) {
    const json js = run("soc_flight", "--frames 3");
    bool any = false;
    for (const json& f : js["frames"]) {
        if (f["done"].get<bool>()) {
            EXPECT_GT(f["latency_cycles"].get<double>(), 0);
            continue;
        }
        any = true;
        EXPECT_TRUE(f["done_cycle"].is_null());
        EXPECT_TRUE(f["latency_cycles"].is_null());
    }
    EXPECT_TRUE(any);
    for (const char* b : {"feature_extractor", "match_executor", "rectifier", "ethernet"})
        EXPECT_TRUE(js["stages"].contains(b)) << b;
}

// The VCD's busy signal of a block is high exactly its busy cycles in stats.json.
TEST(Soc, VcdBusyEqualsStatsBusy) {
    const json js = run("soc_vcd", "--frames 4 --vcd --set soc.width=160 --set soc.height=120");
    std::istringstream vcd(slurp("soc_vcd/trace.vcd"));
    std::map<std::string, std::string> ids;  // block -> id of its busy signal
    std::vector<std::string> scope;
    std::string line;
    while (std::getline(vcd, line) && line != "$enddefinitions $end") {
        std::istringstream ls(line);
        std::string tok, type, width, id, name;
        ls >> tok;
        if (tok == "$scope") {
            ls >> type >> name;
            scope.push_back(name);
        } else if (tok == "$upscope") {
            scope.pop_back();
        } else if (tok == "$var") {
            ls >> type >> width >> id >> name;
            if (name == "busy" || (name == "tx" && scope.back() == "ethernet"))
                ids[scope.back()] = id;
        }
    }
    std::map<std::string, long long> high, since;
    std::map<std::string, int> value;
    long long t = 0;
    while (std::getline(vcd, line)) {
        if (line.empty() || line[0] == '$') continue;
        if (line[0] == '#') {
            t = std::stoll(line.substr(1));
            continue;
        }
        if (line[0] != '0' && line[0] != '1') continue;
        for (const auto& [block, id] : ids) {
            if (line.substr(1) != id) continue;
            const int v = line[0] - '0';
            if (v == 1 && value[block] == 0) since[block] = t;
            if (v == 0 && value[block] == 1) high[block] += t - since[block];
            value[block] = v;
        }
    }
    for (const char* b : {"feature_extractor", "rectifier", "match_executor", "dma", "ethernet"}) {
        ASSERT_TRUE(ids.count(b)) << b;
        const double cycles = js["stages"][b]["busy_cycles"];
        EXPECT_GT(cycles, 0) << b;
        EXPECT_NEAR(cycles, static_cast<double>(high[b]) / 10000.0, 1.0) << b;
    }
}

TEST(Soc, BadConfigurationFailsWithOneLine) {
    const char* cases[] = {"--set me.cores=0",
                           "--set nope.key=1",
                           "--set soc.width=40",
                           "--set rect.line_buffer_lines=1 --set rect.calib=" BINOFEAT_SOURCE_DIR
                           "/configs/opencv_stereo_calib.yml",
                           "--left /nonexistent.png --right /nonexistent.png",
                           "--frames 0",
                           "--set camera.mode=sometimes",
                           "--set dma.ring_bytes=1000",
                           "--set fe.count=2 --set soc.mode=monocular",
                           "--set ddr.burst_beats=17",
                           "--set ddr.beat_bytes=3",
                           "--set ddr.timing=/nonexistent.cfg",
                           "--vcd --vcd-blocks nope,ddr",
                           "--vcd-start 10",
                           "--vcd --vcd-start 100 --vcd-end 50",
                           "--config /tmp",
                           "--set soc.width=0xA0",
                           "--frames 1e0"};
    for (const char* c : cases) {
        EXPECT_EQ(2, sim("soc_bad", c)) << c;
        const std::string err = slurp("soc_bad.err");
        EXPECT_EQ(0u, err.find("binofeat-sim: error: ")) << c << ": " << err;
        EXPECT_EQ(1, std::count(err.begin(), err.end(), '\n')) << "one line: " << c << ": " << err;
        EXPECT_EQ(std::string::npos, slurp("soc_bad/stats.json").find("fps")) << c;
        EXPECT_FALSE(binofeat::test::exists("soc_bad")) << "no empty output folder: " << c;
    }
}

namespace {

// The matches.csv rows an ethernet.pcap carries, decoded here by docs/formats.md's layout (not
// by the model's own decoder): the payload's version and, in version 2, the coordinate width
// in the flags' upper nibble. `versions` collects the (version, width) pairs seen.
std::vector<std::string> decode_pcap(const std::string& path,
                                     std::set<std::pair<int, int>>& versions) {
    const std::string s = slurp(path);
    const auto byte = [&s](std::size_t i) {
        return static_cast<std::uint64_t>(static_cast<unsigned char>(s.at(i)));
    };
    const auto le32 = [&](std::size_t i) {
        return byte(i) | byte(i + 1) << 8 | byte(i + 2) << 16 | byte(i + 3) << 24;
    };
    std::vector<std::string> rows;
    for (std::size_t at = 24; at + 16 <= s.size();) {
        const std::size_t length = le32(at + 8), payload = at + 16 + 42;  // Ethernet, IPv4, UDP
        at += 16 + length;
        const int version = static_cast<int>(byte(payload + 2)),
                  flags = static_cast<int>(byte(payload + 3));
        const int c = version == 1 ? 10 : flags >> 4;
        versions.insert({version, c});
        const std::uint64_t frame = byte(payload + 4) << 8 | byte(payload + 5);
        const std::size_t count = byte(payload + 8) << 8 | byte(payload + 9);
        for (std::size_t i = 0; i < count; ++i) {
            std::uint64_t w = 0;
            for (std::size_t k = 0; k < 8; ++k) w = w << 8 | byte(payload + 10 + 8 * i + k);
            const auto field = [&](int from, int bits) {
                return std::to_string((w >> (64 - from - bits)) & ((1u << bits) - 1u));
            };
            rows.push_back(std::to_string(frame) + (w >> 63 ? ",trace," : ",stereo,") +
                           field(1, c) + "," + field(1 + c, c) + "," + field(1 + 2 * c, c) + "," +
                           field(1 + 3 * c, c) + "," + field(1 + 4 * c, 8));
        }
    }
    std::sort(rows.begin(), rows.end());
    return rows;
}

}  // namespace

// The paper's 10-bit coordinates in version 1 payloads; an HD image's 11 bits in version 2. In
// both, the pcap carries exactly matches.csv's rows, and tshark sees one UDP stream.
TEST(Soc, EthernetPcapDecodesAsOneUdpStreamCarryingEveryMatch) {
    const std::pair<std::string, std::string> cases[] = {
        {"soc_pcap", "--frames 4"},
        {"soc_pcap_hd",
         "--frames 3 --set soc.width=1280 --set soc.height=720 --set "
         "soc.coordinate_bits=11 --set algo.max_records=4096"}};
    for (const auto& [dir, args] : cases) {
        run(dir, args);
        std::istringstream csv(slurp(dir + "/matches.csv"));
        std::vector<std::string> rows;
        int widest = 0;
        for (std::string line; std::getline(csv, line);) {
            if (line.rfind("frame,", 0) == 0) continue;
            rows.push_back(line);
            int x0 = 0;
            std::sscanf(line.c_str(), "%*d,%*[a-z],%d", &x0);
            widest = std::max(widest, x0);
        }
        std::sort(rows.begin(), rows.end());
        ASSERT_GT(rows.size(), 100u) << args;
        std::set<std::pair<int, int>> versions;
        EXPECT_EQ(rows, decode_pcap(dir + "/ethernet.pcap", versions)) << args;
        if (dir == "soc_pcap") {
            EXPECT_EQ((std::set<std::pair<int, int>>{{1, 10}}), versions);
        } else {
            EXPECT_EQ((std::set<std::pair<int, int>>{{2, 11}}), versions);
            EXPECT_GE(widest, 1024) << "no x0 needs the 11th bit";
        }
        if (std::system("command -v tshark >/dev/null 2>&1") != 0)
            GTEST_SKIP() << "tshark not installed";
        ASSERT_EQ(0, std::system(("tshark -r " + dir +
                                  "/ethernet.pcap -T fields -e udp.srcport -e udp.dstport "
                                  "-e data.len > " +
                                  dir + "/fields.txt 2>/dev/null")
                                     .c_str()));
        std::istringstream in(slurp(dir + "/fields.txt"));
        std::size_t results = 0, packets = 0;
        std::set<std::string> streams;
        for (std::string src, dst; in >> src >> dst;) {
            std::size_t len = 0;
            in >> len;
            streams.insert(src + ">" + dst);
            results += (len - 10) / 8;  // 10-byte payload header, 8 bytes per result
            ++packets;
        }
        EXPECT_GE(packets, 3u) << args;
        EXPECT_EQ(1u, streams.size()) << args;
        EXPECT_EQ(rows.size(), results) << args;
    }
}

TEST(Soc, VideoInputRunsMonocularAndASizeMismatchIsNamed) {
    const std::string video = kData + "/vtest.avi";
    const json js = run(
        "soc_video", "--frames 3 --video " + video + " --set soc.width=768 --set soc.height=576");
    EXPECT_EQ("monocular", js["config"]["soc.mode"]);
    EXPECT_EQ("monocular", js["mode"]);
    EXPECT_GT(js["fps"].get<double>(), 0);
    EXPECT_EQ(2, sim("soc_video_bad", "--frames 3 --video " + video));
    EXPECT_NE(std::string::npos, slurp("soc_video_bad.err").find("768x576"));
}

// The Zynq memory path: per-port figures at the paper preset, and a port too narrow for the
// cameras and the rectifier limits the rate (the ideal model, a bandwidth counter, cannot see it).
TEST(Soc, MemoryPathReportsItsPortsAndANarrowPortLimits) {
    const json js = run("soc_ddr3", kPaper + "--frames 10");
    const json& ddr = js["ddr"];
    EXPECT_EQ("ddr3", ddr["model"]);
    const std::pair<const char*, const char*> ports[] = {{"S_AXI_HP0", "capture_L"},
                                                         {"S_AXI_HP1", "capture_R"},
                                                         {"S_AXI_HP2", "rectifier"},
                                                         {"S_AXI_HP3", "dma"},
                                                         {"cpu", "arm"}};
    for (const auto& [port, master] : ports) {
        const json& p = ddr["ports"][port];
        EXPECT_EQ(master, p["master"]) << port;
        EXPECT_GT(p["transactions"].get<int>(), 0) << port;
        // At least the fixed 30 cycles and the 16 beats of a burst on the port.
        EXPECT_GT(p["latency_cycles"]["p50"].get<double>(), 46) << port;
        EXPECT_GE(p["latency_cycles"]["p99"].get<double>(),
                  p["latency_cycles"]["p50"].get<double>());
        EXPECT_GT(p["row_hit_rate"].get<double>(), 0.5) << port;
        EXPECT_LE(p["row_hit_rate"].get<double>(), 1.0) << port;
    }
    EXPECT_EQ(0u, ddr["ports"]["S_AXI_HP0"]["bytes_read"].get<std::uint64_t>());
    EXPECT_EQ(0u, ddr["ports"]["S_AXI_HP2"]["bytes_written"].get<std::uint64_t>());
    // All-bank refresh: tRFC / tREFI = 86 / 4160 of the time.
    EXPECT_NEAR(86.0 / 4160, ddr["device"]["refresh_share"].get<double>(), 0.002);
    EXPECT_GT(ddr["device"]["efficiency"].get<double>(), 0.3);
    EXPECT_LT(ddr["device"]["data_bus_utilisation"].get<double>(), 0.2) << "162 fps is light";

    const int rc = sim("soc_narrow", kPaper + "--frames 10 --set ddr.beat_bytes=1");
    const json narrow = stats("soc_narrow");
    ASSERT_TRUE(narrow.is_object());
    if (rc == 0) {
        EXPECT_LT(narrow["fps"].get<double>(), 162.0);
        EXPECT_GT(narrow["ddr"]["ports"]["S_AXI_HP2"]["read_channel_utilisation"].get<double>(),
                  0.8);
    } else {
        EXPECT_EQ("unsustainable", narrow["status"]);
    }
    const json ideal = run("soc_narrow_ideal",
                           kPaper + "--frames 10 --set ddr.beat_bytes=1 --set ddr.model=ideal");
    EXPECT_GE(ideal["fps"].get<double>(), 162.0);
    EXPECT_FALSE(ideal["ddr"].contains("ports"));
}

// A real map's LUT is read from DDR, a row ahead of the output (its bytes appear in the DDR
// traffic), or held on chip (its bits appear instead); the features do not change.
TEST(Soc, RectificationMapCostsDdrTrafficOrBram) {
    const std::string calib =
        "--set rect.calib=" BINOFEAT_SOURCE_DIR "/configs/opencv_stereo_calib.yml ";
    const json lut = run("soc_lut_ddr", kPaper + "--frames 6 " + calib);
    const json bram =
        run("soc_lut_bram", kPaper + "--frames 6 " + calib + "--set rect.map=lut_bram");
    const json none = run("soc_lut_none", kPaper + "--frames 6");
    const std::uint64_t read = lut["rectifier_map"]["lut_bytes_read"];
    const std::uint64_t table = lut["rectifier_map"]["lut_bytes_per_camera"];
    EXPECT_EQ(640u * 480 * 4, table) << "2 x 15-bit fields, 4 bytes an entry";
    EXPECT_GE(read, 6 * 2 * table) << "every image's table, at least";
    EXPECT_EQ(0u, bram["rectifier_map"]["lut_bytes_read"].get<std::uint64_t>());
    // The processed frames are the same, so the DDR reads differ by the LUT traffic alone.
    EXPECT_EQ(lut["ddr"]["bytes_read"].get<std::uint64_t>() -
                  bram["ddr"]["bytes_read"].get<std::uint64_t>(),
              read);
    EXPECT_EQ(2u * table * 8, bram["rectifier_map"]["on_chip_bits"].get<std::uint64_t>());
    EXPECT_EQ(4u * 640 * 4 * 8, lut["rectifier_map"]["on_chip_bits"].get<std::uint64_t>());
    EXPECT_GT(lut["ddr"]["ports"]["S_AXI_HP2"]["read_channel_utilisation"].get<double>(),
              2 * bram["ddr"]["ports"]["S_AXI_HP2"]["read_channel_utilisation"].get<double>());
    EXPECT_EQ(slurp("soc_lut_ddr/features.csv"), slurp("soc_lut_bram/features.csv"));
    EXPECT_EQ("identity", none["rectifier_map"]["map"]);
    EXPECT_EQ(0u, none["rectifier_map"]["lut_bytes_read"].get<std::uint64_t>());
}

// Two extractors, one per camera: the rate doubles when the cameras can feed them, otherwise
// the cameras are named; the features are those of one extractor.
TEST(Soc, TwoExtractorsDoubleTheRateWhenTheCamerasCanFeedThem) {
    const json fast =
        run("soc_fe2_fast", kPaper + "--frames 10 --set fe.count=2 --set camera.pclk_mhz=150");
    EXPECT_GE(fast["fps"].get<double>(), 325.0);
    EXPECT_LE(fast["fps"].get<double>(), 325.6);
    EXPECT_EQ("feature_extractor", fast["bottleneck"]);
    const json slow = run("soc_fe2", kPaper + "--frames 10 --set fe.count=2");
    EXPECT_EQ("camera_L", slow["bottleneck"]);
    EXPECT_LT(slow["fps"].get<double>(), 325.0);
    EXPECT_GT(slow["fps"].get<double>(), 162.8);
    const std::string in = "--left" + files("left", 1, 3) + " --right" + files("right", 1, 3);
    run("soc_fe1_files", kPaper + in);
    run("soc_fe2_files", kPaper + in + " --set fe.count=2");
    EXPECT_EQ(slurp("soc_fe1_files/features.csv"), slurp("soc_fe2_files/features.csv"));
    EXPECT_EQ(slurp("soc_fe1_files/matches.csv"), slurp("soc_fe2_files/matches.csv"));
}

// A stored baseline guards the figures: a run of the same configuration passes it, a run at
// 99 MHz fails it with exit 4 and a table naming what moved; binofeat-compare shows the same;
// the run's config.cfg repeats it exactly.
TEST(Soc, BaselinesCatchMovedFiguresAndConfigCfgRepeatsARun) {
    const std::string base = BINOFEAT_SOURCE_DIR "/tests/baselines/paper.json";
    EXPECT_EQ(0, sim("soc_base_ok", kPaper + "--baseline " + base)) << slurp("soc_base_ok.err");
    std::system(("rm -rf soc_base_99; " + kSim + " --quiet --out soc_base_99 " + kPaper +
                 "--set soc.pl_clock_mhz=99 --baseline " + base + " >soc_base_99.txt 2>&1")
                    .c_str());
    const std::string table = slurp("soc_base_99.txt");
    EXPECT_NE(std::string::npos, table.find("figures moved")) << table;
    for (const char* moved : {"fps ", "simulated_cycles", "busy_cycles", "MOVED"})
        EXPECT_NE(std::string::npos, table.find(moved)) << moved << "\n" << table;
    EXPECT_EQ(4, sim("soc_base_99b", kPaper + "--set soc.pl_clock_mhz=99 --baseline " + base));
    // The same table for two runs.
    const std::string compare = BINOFEAT_BINARY_DIR "/binofeat-compare";
    EXPECT_EQ(4, WEXITSTATUS(std::system(
                     (compare + " soc_base_ok soc_base_99b > compare.txt 2>&1").c_str())))
        << "binofeat-compare's code for moved figures is binofeat-sim --baseline's";
    EXPECT_NE(std::string::npos, slurp("compare.txt").find("fps "));
    // config.cfg repeats the run.
    run("soc_cfg_a", kPaper + "--set me.cores=3 --set ddr.beat_bytes=4 --frames 6");
    EXPECT_NE(std::string::npos, slurp("soc_cfg_a/config.cfg").find("me.cores"));
    run("soc_cfg_b", "--config soc_cfg_a/config.cfg --frames 6");
    EXPECT_EQ(0, WEXITSTATUS(std::system((compare + " soc_cfg_a soc_cfg_b >/dev/null").c_str())));
    EXPECT_EQ(slurp("soc_cfg_a/features.csv"), slurp("soc_cfg_b/features.csv"));
}

// The matcher variants: the ratio test and the stereo left-right check keep the model
// byte-identical to the reference, and each passes fewer stereo matches than the paper's first
// minimum alone; the left-right check's reverse pass costs the match executor cycles.
TEST(Soc, MatcherVariantsEqualTheReferenceAndCostWhatTheyDo) {
    const std::string in = "--left" + files("left", 1, 3) + " --right" + files("right", 1, 3);
    const auto stereo = [](const std::string& csv) {
        std::stringstream ss(csv);
        int n = 0;
        for (std::string line; std::getline(ss, line);)
            n += line.find(",stereo,") != std::string::npos;
        return n;
    };
    const json base = run("soc_var_base", kPaper + in);
    for (const std::string v : {"--set algo.ratio_percent=80", "--set algo.left_right=true"}) {
        const std::string dir =
            v.find("ratio") != std::string::npos ? "soc_var_ratio" : "soc_var_lr";
        const json js = run(dir, kPaper + in + " " + v);
        ASSERT_EQ(
            0,
            std::system((kRef + " " + in + " " + v + " --out " + dir + "_ref >/dev/null").c_str()));
        EXPECT_EQ(slurp(dir + "_ref/matches.csv"), slurp(dir + "/matches.csv")) << v;
        EXPECT_LT(stereo(slurp(dir + "/matches.csv")), stereo(slurp("soc_var_base/matches.csv")))
            << v;
        if (v.find("left_right") != std::string::npos) {
            // The reverse pass: more iterations and a longer match executor stage.
            EXPECT_GT(js["frames"][1]["match_iterations"].get<int>(),
                      base["frames"][1]["match_iterations"].get<int>());
            EXPECT_GT(js["frames"][1]["stages"]["match_executor"]["end"].get<double>() -
                          js["frames"][1]["stages"]["match_executor"]["start"].get<double>(),
                      base["frames"][1]["stages"]["match_executor"]["end"].get<double>() -
                          base["frames"][1]["stages"]["match_executor"]["start"].get<double>());
        }
    }
}

// --accuracy scores the matches against the generated sequence's ground truth; the left-right
// check trades stereo recall for precision there.
TEST(Soc, AccuracyAgainstTheSequencesGroundTruth) {
    const json a = run("soc_acc", kPaper + "--frames 4 --accuracy");
    const json b = run("soc_acc_lr", kPaper + "--frames 4 --accuracy --set algo.left_right=true");
    for (const char* kind : {"stereo", "trace"}) {
        const json& s = a["accuracy"][kind];
        EXPECT_GT(s["matches"].get<int>(), 100) << kind;
        EXPECT_GT(s["precision"].get<double>(), 0.5) << kind;
        EXPECT_LE(s["precision"].get<double>(), 1.0) << kind;
        EXPECT_GT(s["recall"].get<double>(), 0.5) << kind;
    }
    EXPECT_GT(b["accuracy"]["stereo"]["precision"].get<double>(),
              a["accuracy"]["stereo"]["precision"].get<double>());
    EXPECT_LT(b["accuracy"]["stereo"]["matches"].get<int>(),
              a["accuracy"]["stereo"]["matches"].get<int>());
    EXPECT_EQ(2, sim("soc_acc_files", "--accuracy --image " + kData + "/left01.jpg"))
        << "files have no ground truth";
}
