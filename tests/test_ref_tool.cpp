// binofeat-ref end to end: the files it writes, and what it does with bad input.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "io/io.hpp"
#include "program.hpp"

using namespace std::string_literals;

using binofeat::test::exists;
using binofeat::test::lines;

namespace {

const std::string kTool = BINOFEAT_BINARY_DIR "/binofeat-ref";
const std::string kData = BINOFEAT_DATA;

int run(const std::string& args, std::string* err = nullptr) {
    return binofeat::test::run_program(kTool, args, err);
}

}  // namespace

// The CSV rows are printf's: "%d,%c,%d,%d,%d,%.9g,%s" with the descriptor's hex, and
// "%d,%s,%d,%d,%d,%d,%d", for responses of every magnitude and sign.
TEST(ResultFiles, CsvRowsArePrintfs) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> mantissa(-10, 10);
    std::uniform_int_distribution<int> exponent(-40, 40), coordinate(-5, 1100);
    binofeat::ImageFeatures img;
    img.frame = 65535;
    img.camera = 'R';
    for (int i = 0; i < 2000; ++i) {
        binofeat::Feature f;
        f.x = coordinate(rng);
        f.y = coordinate(rng);
        f.scale = i % 8;
        f.response =
            i % 10 == 0 ? static_cast<double>(i) : std::ldexp(mantissa(rng), exponent(rng));
        f.descriptor = {rng(), i % 3 ? rng() : 0};
        img.features.push_back(f);
    }
    img.features[1].response = 0.0;
    img.features[2].response = 1e300;
    std::string got, want;
    binofeat::append_features_csv(got, img);
    char buf[200];
    for (const auto& f : img.features) {
        std::snprintf(buf, sizeof buf, "%d,%c,%d,%d,%d,%.9g,%s\n", img.frame, img.camera, f.x, f.y,
                      f.scale, f.response, f.descriptor.hex().c_str());
        want += buf;
    }
    EXPECT_EQ(want, got);
    std::vector<binofeat::Match> matches;
    for (int i = 0; i < 500; ++i) {
        matches.push_back(
            {i * 131 - 7, i % 2 ? binofeat::MatchKind::Trace : binofeat::MatchKind::Stereo, i,
             coordinate(rng), coordinate(rng), coordinate(rng), coordinate(rng), i % 129});
    }
    got.clear();
    want.clear();
    binofeat::append_matches_csv(got, matches);
    for (const auto& m : matches) {
        std::snprintf(buf, sizeof buf, "%d,%s,%d,%d,%d,%d,%d\n", m.frame, to_string(m.kind), m.x0,
                      m.y0, m.x1, m.y1, m.distance);
        want += buf;
    }
    EXPECT_EQ(want, got);
}

TEST(RefTool, WritesTheThreeFilesForAStereoPair) {
    std::system("rm -rf ref_pair");
    ASSERT_EQ(0, run("--left " + kData + "/left01.jpg --right " + kData +
                     "/right01.jpg --calib " BINOFEAT_SOURCE_DIR
                     "/configs/opencv_stereo_calib.yml --out ref_pair"));
    const auto f = lines("ref_pair/features.csv");
    ASSERT_FALSE(f.empty());
    EXPECT_EQ("frame,camera,x,y,scale,response,descriptor", f[0]);
    int left = 0, right = 0;
    for (std::size_t i = 1; i < f.size(); ++i) {
        (f[i].find(",L,") != std::string::npos ? left : right)++;
        EXPECT_EQ(32u, f[i].size() - f[i].rfind(',') - 1) << f[i];
    }
    EXPECT_GT(left, 100);
    EXPECT_GT(right, 100);
    const auto m = lines("ref_pair/matches.csv");
    ASSERT_FALSE(m.empty());
    EXPECT_EQ("frame,kind,x0,y0,x1,y1,distance", m[0]);
    EXPECT_GT(m.size(), 50u) << "rectified pair: stereo matches pass the parallel check";
    std::ifstream s("ref_pair/summary.json");
    std::stringstream ss;
    ss << s.rdbuf();
    EXPECT_NE(std::string::npos, ss.str().find("\"algo.threshold\""));
    EXPECT_NE(std::string::npos, ss.str().find("\"stereo_matches\""));
}

TEST(RefTool, MonocularSequenceHasTraceMatchesOnly) {
    std::system("rm -rf ref_mono");
    ASSERT_EQ(0, run("--image " + kData + "/left01.jpg " + kData + "/left02.jpg --out ref_mono"));
    const auto m = lines("ref_mono/matches.csv");
    ASSERT_GT(m.size(), 1u);
    for (std::size_t i = 1; i < m.size(); ++i) EXPECT_EQ(0u, m[i].find("1,trace,")) << m[i];
}

TEST(RefTool, BadInputFailsWithOneLineAndWritesNothing) {
    struct Case {
        std::string args, expect;
    };
    const std::string pair = "--left " + kData + "/left01.jpg --right " + kData + "/right01.jpg";
    const Case cases[] = {
        {"--left /nonexistent.png --right " + kData + "/right01.jpg", "/nonexistent.png"},
        {"--left " + kData + "/stereo_calib.xml --right " + kData + "/right01.jpg", "decode"},
        {"--left " + kData + "/left01.jpg --right " + kData + "/aloeR.jpg", "aloeR.jpg"},
        {"--image tiny.png", "smaller"},
        {pair + " --set algo.nope=3", "algo.nope"},
        {pair + " --set algo.hamming_threshold=300", "out of range"},
        {pair + " --datapath double", "fixed|float"},
        {pair + " --calib /missing_calib.yml", "missing_calib.yml"},
    };
    cv::imwrite("tiny.png", cv::Mat(40, 40, CV_8U, cv::Scalar(7)));
    for (const auto& c : cases) {
        std::system("rm -rf ref_bad");
        std::string err;
        EXPECT_NE(0, run(c.args + " --out ref_bad", &err)) << c.args;
        EXPECT_NE(std::string::npos, err.find(c.expect)) << err;
        EXPECT_EQ(0u, err.find("binofeat-ref: error: ")) << err;
        EXPECT_FALSE(exists("ref_bad/features.csv")) << c.args;
    }
}
