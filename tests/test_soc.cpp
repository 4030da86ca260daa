// The SoC model end to end through binofeat-sim: its features and matches equal binofeat-ref's
// on the same frames, byte for byte, and the fps moves as the hardware would.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

namespace {

const std::string kSim = BINOFEAT_BINARY_DIR "/binofeat-sim";
const std::string kRef = BINOFEAT_BINARY_DIR "/binofeat-ref";
const std::string kData = BINOFEAT_DATA;

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

double number(const std::string& json, const std::string& key) {
    const std::regex re("\"" + key + "\": ([-0-9.e+]+)");
    std::smatch m;
    if (!std::regex_search(json, m, re)) return -1;
    return std::stod(m[1]);
}

double fps(const std::string& dir, const std::string& sets) {
    std::system(("rm -rf " + dir).c_str());
    const int rc = std::system((kSim + " --quiet --frames 6 --out " + dir + " " + sets + " >/dev/null 2>&1").c_str());
    EXPECT_EQ(0, rc) << sets;
    return number(slurp(dir + "/stats.json"), "fps");
}

}  // namespace

TEST(Soc, FeaturesAndMatchesEqualTheReference) {
    const std::string left = kData + "/left01.jpg " + kData + "/left02.jpg " + kData + "/left03.jpg";
    const std::string right = kData + "/right01.jpg " + kData + "/right02.jpg " + kData + "/right03.jpg";
    std::system("rm -rf soc_eq sim_eq ref_eq");
    // A camera slow enough that no frame is dropped: processed frame k is input pair k.
    ASSERT_EQ(0, std::system((kSim + " --quiet --frames 3 --set camera.fps=60 --left " + left +
                              " --right " + right + " --out sim_eq >/dev/null 2>&1").c_str()));
    ASSERT_EQ(0, std::system((kRef + " --left " + left + " --right " + right + " --out ref_eq >/dev/null").c_str()));
    const std::string sf = slurp("sim_eq/features.csv"), rf = slurp("ref_eq/features.csv");
    EXPECT_GT(std::count(rf.begin(), rf.end(), '\n'), 1000);
    EXPECT_EQ(rf, sf);
    const std::string sm = slurp("sim_eq/matches.csv"), rm = slurp("ref_eq/matches.csv");
    EXPECT_GT(std::count(rm.begin(), rm.end(), '\n'), 100);
    EXPECT_EQ(rm, sm);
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
    EXPECT_NEAR(0.5, fps("soc_half", small + "--set soc.pl_clock_mhz=50") / base, 0.005) << "half clock";
    EXPECT_NEAR(60.0, fps("soc_cam60", small + "--set camera.fps=60"), 0.1) << "camera-bound";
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
    const char* cases[] = {"--set me.cores=0", "--set nope.key=1", "--set soc.width=40",
                           "--set rect.line_buffer_lines=1 --set rect.calib=" BINOFEAT_SOURCE_DIR
                           "/configs/opencv_stereo_calib.yml",
                           "--left /nonexistent.png --right /nonexistent.png", "--frames 0"};
    for (const char* c : cases) {
        std::system("rm -rf soc_bad");
        const int rc = std::system((kSim + " --quiet --out soc_bad " + c + " >/dev/null 2>soc_bad.txt").c_str());
        EXPECT_NE(0, rc) << c;
        const std::string err = slurp("soc_bad.txt");
        EXPECT_NE(std::string::npos, err.find("binofeat-sim: error: ")) << c << ": " << err;
        EXPECT_EQ(std::string::npos, slurp("soc_bad/stats.json").find("fps")) << c;
    }
}
