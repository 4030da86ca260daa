// The SoC model end to end through binofeat-sim: its features and matches equal binofeat-ref's
// on the same frames, byte for byte, and the fps moves as the hardware would.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "program.hpp"

using binofeat::test::slurp;

namespace {

const std::string kSim = BINOFEAT_BINARY_DIR "/binofeat-sim";
const std::string kRef = BINOFEAT_BINARY_DIR "/binofeat-ref";
const std::string kData = BINOFEAT_DATA;

double number(const std::string& json, const std::string& key) {
    const std::regex re("\"" + key + "\": ([-0-9.e+]+)");
    std::smatch m;
    if (!std::regex_search(json, m, re)) return -1;
    return std::stod(m[1]);
}

double fps(const std::string& dir, const std::string& sets) {
    std::system(("rm -rf " + dir).c_str());
    const int rc = std::system(
        (kSim + " --quiet --frames 6 --out " + dir + " " + sets + " >/dev/null 2>&1").c_str());
    EXPECT_EQ(0, rc) << sets;
    return number(slurp(dir + "/stats.json"), "fps");
}

}  // namespace

TEST(Soc, FeaturesAndMatchesEqualTheReference) {
    const std::string left =
        kData + "/left01.jpg " + kData + "/left02.jpg " + kData + "/left03.jpg";
    const std::string right =
        kData + "/right01.jpg " + kData + "/right02.jpg " + kData + "/right03.jpg";
    std::system("rm -rf soc_eq sim_eq ref_eq");
    // A camera slow enough that no frame is dropped: processed frame k is input pair k.
    ASSERT_EQ(0, std::system((kSim + " --quiet --frames 3 --set camera.fps=60 --left " + left +
                              " --right " + right + " --out sim_eq >/dev/null 2>&1")
                                 .c_str()));
    ASSERT_EQ(
        0,
        std::system(
            (kRef + " --left " + left + " --right " + right + " --out ref_eq >/dev/null").c_str()));
    const std::string sf = slurp("sim_eq/features.csv"), rf = slurp("ref_eq/features.csv");
    EXPECT_GT(std::count(rf.begin(), rf.end(), '\n'), 1000);
    EXPECT_EQ(rf, sf);
    const std::string sm = slurp("sim_eq/matches.csv"), rm = slurp("ref_eq/matches.csv");
    EXPECT_GT(std::count(rm.begin(), rm.end(), '\n'), 100);
    EXPECT_EQ(rm, sm);
}

// With the shipped calibration: the rectification block's output is the reference remap, so
// the features and matches still agree byte for byte.
TEST(Soc, RectifiedFeaturesAndMatchesEqualTheReference) {
    const std::string calib = BINOFEAT_SOURCE_DIR "/configs/opencv_stereo_calib.yml";
    const std::string left = kData + "/left05.jpg " + kData + "/left06.jpg";
    const std::string right = kData + "/right05.jpg " + kData + "/right06.jpg";
    std::system("rm -rf sim_rect ref_rect");
    ASSERT_EQ(
        0, std::system((kSim + " --quiet --frames 2 --set camera.fps=60 --set rect.calib=" + calib +
                        " --left " + left + " --right " + right + " --out sim_rect >/dev/null 2>&1")
                           .c_str()));
    ASSERT_EQ(0, std::system((kRef + " --calib " + calib + " --left " + left + " --right " + right +
                              " --out ref_rect >/dev/null")
                                 .c_str()));
    EXPECT_EQ(slurp("ref_rect/features.csv"), slurp("sim_rect/features.csv"));
    const std::string m = slurp("ref_rect/matches.csv");
    EXPECT_GT(std::count(m.begin(), m.end(), '\n'), 50);
    EXPECT_EQ(m, slurp("sim_rect/matches.csv"));
}

TEST(Soc, PaperPresetsGiveThePaperFigures) {
    const double bi = fps("soc_bi", "--config " BINOFEAT_SOURCE_DIR "/configs/paper.cfg");
    EXPECT_GE(bi, 162.0);
    EXPECT_LE(bi, 162.8);
    const double mono = fps("soc_mono", "--config " BINOFEAT_SOURCE_DIR "/configs/paper_mono.cfg");
    EXPECT_GE(mono, 325.0);
    EXPECT_LE(mono, 325.6);
}

TEST(Soc, FiguresMoveAsTheHardwareWould) {
    // 320x240 with a camera fast enough for 651 fps (1428 fps at 120 MHz pclk).
    const std::string small = "--set soc.width=320 --set soc.height=240 --set camera.pclk_mhz=120 ";
    const double full = fps("soc_full", "");
    const double base = fps("soc_base", small);
    EXPECT_NEAR(4.0, base / full, 0.02) << "a quarter of the pixels, extractor-bound";
    EXPECT_NEAR(0.5, fps("soc_half", small + "--set soc.pl_clock_mhz=50") / base, 0.005)
        << "half clock";
    EXPECT_NEAR(60.0, fps("soc_cam60", small + "--set camera.fps=60"), 0.1) << "camera-bound";
    EXPECT_NEAR(1e8 / (2.0 * 64 * 64), fps("soc_64", "--set soc.width=64 --set soc.height=64"), 1)
        << "the smallest images still run at one pixel per clock";
    // A starved DDR: the capture FIFOs hold a frame so that capture survives, and the
    // rectifier's reads set the pace.
    const double starved =
        fps("soc_ddr", small + "--set ddr.bytes_per_cycle=0.3 --set capture.fifo_lines=240");
    EXPECT_LT(starved, base * 0.5);
    const std::string js = slurp("soc_ddr/stats.json");
    const double util = number(js.substr(js.find("\"ddr\": {\"bytes_read\"")), "utilisation");
    EXPECT_GT(util, 0.9);
}

TEST(Soc, BadConfigurationFailsWithOneLine) {
    const char* cases[] = {"--set me.cores=0",
                           "--set nope.key=1",
                           "--set soc.width=40",
                           "--set rect.line_buffer_lines=1 --set rect.calib=" BINOFEAT_SOURCE_DIR
                           "/configs/opencv_stereo_calib.yml",
                           "--left /nonexistent.png --right /nonexistent.png",
                           "--frames 0"};
    for (const char* c : cases) {
        std::system("rm -rf soc_bad");
        const int rc = std::system(
            (kSim + " --quiet --out soc_bad " + c + " >/dev/null 2>soc_bad.txt").c_str());
        EXPECT_NE(0, rc) << c;
        const std::string err = slurp("soc_bad.txt");
        EXPECT_NE(std::string::npos, err.find("binofeat-sim: error: ")) << c << ": " << err;
        EXPECT_EQ(std::string::npos, slurp("soc_bad/stats.json").find("fps")) << c;
    }
}

// One match-core group and full sections: the matcher is the bottleneck, and every frame's
// matching takes exactly the FSM's documented cycles (docs/timing.md), summed over iterations:
// LOAD g + RUNNING (max(|RR|, |RP|) + core_latency) + TRANSPORT (g x enabled kinds) + CLEAR.
TEST(Soc, OneMatchCoreMakesTheMatcherTheBottleneck) {
    const double f = fps("soc_me1", "--frames 6 --set me.cores=1 --set algo.threshold=5");
    const std::string js = slurp("soc_me1/stats.json");
    const std::regex frame_re(
        "\\{\"frame\": (\\d+),[^\\n]*\"features_L\": (\\d+), \"features_R\": (\\d+)[^\\n]*"
        "\"match\": \\{\"start\": (\\d+), \"end\": (\\d+)\\}");
    std::vector<std::array<double, 5>> frames;
    for (std::sregex_iterator it(js.begin(), js.end(), frame_re), end; it != end; ++it) {
        frames.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]),
                          std::stod((*it)[4]), std::stod((*it)[5])});
    }
    ASSERT_GE(frames.size(), 5u);
    const double latency = 2, clear = 1;  // me.core_latency, me.clear_cycles defaults
    double sum = 0;
    for (std::size_t k = 0; k < frames.size(); ++k) {
        const double nl = frames[k][1], nr = frames[k][2];
        const double np = k > 0 ? frames[k - 1][1] : 0;
        const double kinds = k > 0 ? 2 : 1;
        const double expected = nl * (1 + std::max(nr, np) + latency + kinds + clear);
        EXPECT_EQ(expected, frames[k][4] - frames[k][3]) << "frame " << k;
        if (k >= 2) sum += expected;
    }
    EXPECT_GT(frames[2][1], 1000) << "sections nearly full";
    const double period = sum / static_cast<double>(frames.size() - 2);
    EXPECT_NEAR(1e8 / period, f, f * 0.01) << "fps follows the FSM";
    EXPECT_LT(f, 162.0 * 0.7);
}

TEST(Soc, EthernetPcapDecodesAsOneUdpStreamCarryingEveryMatch) {
    std::system("rm -rf soc_pcap");
    ASSERT_EQ(0,
              std::system((kSim + " --quiet --frames 4 --out soc_pcap >/dev/null 2>&1").c_str()));
    const std::string csv = slurp("soc_pcap/matches.csv");
    const long matches = std::count(csv.begin(), csv.end(), '\n') - 1;
    ASSERT_GT(matches, 100);
    if (std::system("command -v tshark >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "tshark not installed";
    ASSERT_EQ(
        0, std::system("tshark -r soc_pcap/ethernet.pcap -T fields -e udp.srcport -e udp.dstport "
                       "-e data.len > soc_pcap/fields.txt 2>/dev/null"));
    std::istringstream in(slurp("soc_pcap/fields.txt"));
    long results = 0, packets = 0;
    std::set<std::string> streams;
    for (std::string src, dst; in >> src >> dst;) {
        long len = 0;
        in >> len;
        streams.insert(src + ">" + dst);
        results += (len - 10) / 8;  // 10-byte payload header, 8 bytes per result
        ++packets;
    }
    EXPECT_GE(packets, 4);
    EXPECT_EQ(1u, streams.size());
    EXPECT_EQ(matches, results);
}

TEST(Soc, VideoInputRunsMonocularAndASizeMismatchIsNamed) {
    const std::string video = kData + "/vtest.avi";
    std::system("rm -rf soc_video");
    ASSERT_EQ(
        0, std::system((kSim + " --quiet --frames 3 --video " + video +
                        " --set soc.width=768 --set soc.height=576 --out soc_video >/dev/null 2>&1")
                           .c_str()));
    const std::string js = slurp("soc_video/stats.json");
    EXPECT_NE(std::string::npos, js.find("\"soc.mode\": \"monocular\""));
    EXPECT_GT(number(js, "fps"), 0);
    std::system("rm -rf soc_video_bad");
    EXPECT_NE(0, std::system((kSim + " --quiet --frames 3 --video " + video +
                              " --out soc_video_bad >/dev/null 2>soc_video_bad.txt")
                                 .c_str()));
    EXPECT_NE(std::string::npos, slurp("soc_video_bad.txt").find("768x576"));
}
