// binofeat-ref end to end: the files it writes, and what it does with bad input.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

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
