// The evaluation metrics on hand-built cases with known answers, the homography loader, the aloe
// ground-truth scaling, and binofeat-eval --quick end to end.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "eval/eval.hpp"
#include "eval/eval_methods.hpp"
#include "io/io.hpp"
#include "program.hpp"

using namespace binofeat;
using namespace binofeat::eval;

namespace {

const std::string kTool = BINOFEAT_BINARY_DIR "/binofeat-eval";
const std::string kData = BINOFEAT_DATA;

using test::exists;
using test::lines;

int run(const std::string& args, std::string* err = nullptr) {
    return test::run_program(kTool, args, err);
}

Feature feature(int x, int y, std::uint64_t hi, std::uint64_t lo = 0) {
    Feature f;
    f.x = x;
    f.y = y;
    f.descriptor = {hi, lo};
    return f;
}

}  // namespace

TEST(Homography, TranslationCase_PrecisionTwoThirdsRecallTwoThirds) {
    const Homography H = Homography::translation(10, 5);
    // Four key points in image 0; image 1 holds three of them moved by H (one 2 px off, within the
    // 3 px tolerance) and one unrelated point: 3 correspondences.
    const std::vector<Point> kp0 = {{0, 0}, {20, 0}, {0, 20}, {50, 50}};
    const std::vector<Point> kp1 = {{10, 5}, {32, 5}, {10, 25}, {200, 200}};
    EXPECT_EQ(3, homography_correspondences(kp0, kp1, H, 3.0));
    // Three matches: two correct, one pointing at the wrong key point.
    std::vector<PutativeMatch> m = {{kp0[0], kp1[0], 5}, {kp0[1], kp1[1], 7}, {kp0[2], kp1[3], 9}};
    for (auto& x : m) x.correct = homography_correct(x.p0, x.p1, H, 3.0);
    EXPECT_TRUE(m[0].correct);
    EXPECT_TRUE(m[1].correct);
    EXPECT_FALSE(m[2].correct);
    const Score s = score_at(m, 24, 3);
    EXPECT_EQ(3, s.matches);
    EXPECT_EQ(2, s.correct);
    EXPECT_EQ(1, s.false_matches());
    EXPECT_DOUBLE_EQ(2.0 / 3.0, s.precision());
    EXPECT_DOUBLE_EQ(2.0 / 3.0, s.recall());
    // Threshold 7 drops the false match; threshold 4 drops everything.
    EXPECT_DOUBLE_EQ(1.0, score_at(m, 7, 3).precision());
    EXPECT_DOUBLE_EQ(2.0 / 3.0, score_at(m, 7, 3).recall());
    EXPECT_EQ(0, score_at(m, 4, 3).matches);
    EXPECT_DOUBLE_EQ(1.0, score_at(m, 4, 3).precision()) << "no match, no false match";
    EXPECT_DOUBLE_EQ(0.0, score_at(m, 4, 3).recall());
    const auto curve = sweep(m, integer_thresholds(10), 3);
    ASSERT_EQ(11u, curve.size());
    EXPECT_EQ(1, curve[5].score.matches);
    EXPECT_EQ(3, curve[10].score.matches);
}

TEST(Homography, CorrespondencesAreNotOneToOne) {
    const Homography H;  // identity
    const std::vector<Point> kp0 = {{10, 10}, {12, 10}, {100, 100}};
    const std::vector<Point> kp1 = {{11, 10}};
    EXPECT_EQ(2, homography_correspondences(kp0, kp1, H, 3.0));
    EXPECT_EQ(0, homography_correspondences(kp0, kp1, H, 0.5));
}

TEST(Homography, SimilarityYawAndInverse) {
    const Homography S = Homography::similarity(100, 50, 1.3, 30);
    Point p;
    ASSERT_TRUE(S.map({100, 50}, p));
    EXPECT_NEAR(100, p.x, 1e-9);
    EXPECT_NEAR(50, p.y, 1e-9);
    ASSERT_TRUE(S.map({110, 50}, p));
    EXPECT_NEAR(13.0, std::hypot(p.x - 100, p.y - 50), 1e-9);
    EXPECT_NEAR(-30.0, std::atan2(p.y - 50, p.x - 100) * 180 / M_PI, 1e-9)
        << "positive angles turn counter-clockwise on screen (y down)";
    const Homography Y = Homography::yaw(500, 319.5, 239.5, 25);
    ASSERT_TRUE(Y.map({319.5, 239.5}, p));
    EXPECT_NEAR(319.5, p.x, 1e-9);
    EXPECT_NEAR(239.5, p.y, 1e-9);
    const Homography I = Y.inverse() * Y;
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(i % 4 == 0 ? 1.0 : 0.0, I.h[i] / I.h[8], 1e-12);
}

TEST(Homography, LoadsH1to3p) {
    const Homography H = load_homography(kData + "/H1to3p.xml");
    EXPECT_DOUBLE_EQ(7.6285898e-01, H.h[0]);
    EXPECT_DOUBLE_EQ(-2.9922929e-01, H.h[1]);
    EXPECT_DOUBLE_EQ(2.2567123e+02, H.h[2]);
    EXPECT_DOUBLE_EQ(-7.6999973e+01, H.h[5]);
    EXPECT_DOUBLE_EQ(3.4663091e-04, H.h[6]);
    EXPECT_DOUBLE_EQ(1.0, H.h[8]);
}

TEST(Homography, LoadsTextAndRejectsBadFiles) {
    {
        std::ofstream("h_text.txt") << "2 0 1\n0 2 3\n0 0 2\n";
        std::ofstream("h_short.txt") << "1 0 0 0 1\n";
        std::ofstream("h_bad.xml") << "<?xml version=\"1.0\"?>\n<opencv_storage>\n"
                                      "<n>7</n>\n</opencv_storage>\n";
    }
    const Homography H = load_homography("h_text.txt");
    EXPECT_DOUBLE_EQ(1.0, H.h[0]) << "normalised to h33 = 1";
    EXPECT_DOUBLE_EQ(0.5, H.h[2]);
    EXPECT_DOUBLE_EQ(1.5, H.h[5]);
    EXPECT_THROW(load_homography("h_short.txt"), InputError);
    EXPECT_THROW(load_homography("h_bad.xml"), InputError);
    EXPECT_THROW(load_homography("no_such_homography.xml"), InputError);
}

TEST(Repeatability, OneToOneWithinTheOverlap) {
    // Image 1 (120 x 100) shows image 0 shifted right by 50; the border is 5 px.
    const Homography H = Homography::translation(50, 0);
    const std::vector<Point> kp0 = {{20, 50}, {30, 50}, {31, 51}, {80, 50}};
    // (70, 50) repeats (20, 50); (81, 50) is within 3 px of two mapped image-0 points; (60, 10)
    // is not repeated; (20, 50) lies left of what image 0 shows.
    const std::vector<Point> kp1 = {{70, 50}, {81, 50}, {60, 10}, {20, 50}};
    const Repeatability r = repeatability(kp0, 120, 100, kp1, 120, 100, H, 3.0, 5.0);
    EXPECT_EQ(3, r.in_overlap0) << "(80, 50) maps to x = 130, outside image 1";
    EXPECT_EQ(3, r.in_overlap1) << "(20, 50) maps to x = -30, outside image 0";
    EXPECT_EQ(2, r.repeated) << "(30, 50) and (31, 51) share (81, 50): counted once";
    EXPECT_DOUBLE_EQ(2.0 / 3.0, r.rate);
}

TEST(Stereo, CorrectnessCorrespondencesAndParallelCheck) {
    const float nan = std::nanf("");
    Plane<float> d(100, 50, 10.0f);
    d.at(40, 20) = nan;
    const StereoTolerance tol;  // 1.5 px both ways
    EXPECT_TRUE(stereo_correct({60, 20}, {50, 20}, d, tol));
    EXPECT_TRUE(stereo_correct({60, 20}, {51.5, 21.5}, d, tol));
    EXPECT_FALSE(stereo_correct({60, 20}, {52, 20}, d, tol)) << "disparity 8 against 10";
    EXPECT_FALSE(stereo_correct({60, 20}, {50, 22}, d, tol)) << "rows 2 apart";
    EXPECT_FALSE(stereo_correct({40, 20}, {30, 20}, d, tol)) << "no ground truth: not correct";
    const std::vector<Point> left = {{60, 20}, {40, 20}, {70, 30}, {80, 40}};
    const std::vector<Point> right = {{50, 20}, {30, 20}, {61, 31}, {10, 40}};
    EXPECT_EQ(2, stereo_correspondences(left, right, d, tol));
    MatchParams p;  // tolerance 2, max disparity 128
    EXPECT_TRUE(passes_parallel({60, 20}, {50, 22}, p));
    EXPECT_FALSE(passes_parallel({60, 20}, {50, 22.5}, p));
    EXPECT_FALSE(passes_parallel({60, 20}, {61, 20}, p)) << "negative disparity";
    EXPECT_TRUE(passes_parallel({200, 20}, {72, 20}, p));
    EXPECT_FALSE(passes_parallel({200, 20}, {71, 20}, p));
}

TEST(Stereo, AloeGroundTruthHalving) {
    ImageU8 gt(4, 2);
    const std::uint8_t v[] = {10, 12, 40, 0, 14, 16, 40, 40};
    std::copy(std::begin(v), std::end(v), gt.data.begin());
    const Plane<float> h = downscale_disparity(gt, 2);
    ASSERT_EQ(2, h.width);
    ASSERT_EQ(1, h.height);
    EXPECT_FLOAT_EQ(6.5f, h.at(0, 0)) << "mean 13 of the block, in half-size pixels";
    EXPECT_TRUE(std::isnan(h.at(1, 0))) << "one unknown pixel makes the block unknown";

    const StereoPair aloe = aloe_pair(kData);
    ASSERT_EQ(641, aloe.left.width);
    ASSERT_EQ(555, aloe.left.height);
    ASSERT_EQ(641, aloe.disparity.width);
    ASSERT_EQ(555, aloe.disparity.height);
    float lo = 1e9f, hi = 0;
    for (float x : aloe.disparity.data) {
        if (!std::isnan(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    }
    EXPECT_GE(lo, 21.5f);
    EXPECT_LE(hi, 105.5f) << "aloeGT holds full-size disparities up to 211";
    // The halved disparity brings left patches onto right patches; the unscaled one does not.
    auto sad = [&](double scale) {
        double total = 0;
        int n = 0;
        for (int y = 20; y < aloe.left.height - 20; y += 7) {
            for (int x = 120; x < aloe.left.width - 20; x += 7) {
                const float dv = aloe.disparity.at(x, y);
                if (std::isnan(dv)) continue;
                const int xr = static_cast<int>(std::lround(x - scale * dv));
                if (xr < 3) continue;
                for (int dy = -3; dy <= 3; ++dy) {
                    for (int dx = -3; dx <= 3; ++dx) {
                        total +=
                            std::abs(aloe.left.at(x + dx, y + dy) - aloe.right.at(xr + dx, y + dy));
                    }
                }
                ++n;
            }
        }
        return total / (49.0 * n);
    };
    EXPECT_LT(sad(1.0), 10.0);
    EXPECT_GT(sad(2.0), 2 * sad(1.0));
    EXPECT_GT(sad(0.5), 2 * sad(1.0));
}

TEST(Agreement, KeyPointsByPositionBitsOverCommonOnes) {
    const std::vector<Feature> a = {feature(1, 1, 0), feature(2, 2, 0xF), feature(3, 3, 0)};
    const std::vector<Feature> b = {feature(2, 2, 0x0), feature(3, 3, 0), feature(4, 4, 0),
                                    feature(5, 5, 0)};
    const Agreement g = compare_features(a, b);
    EXPECT_EQ(2, g.common);
    EXPECT_DOUBLE_EQ(2.0 / 4.0, g.keypoint_agreement()) << "common / max(3, 4)";
    EXPECT_DOUBLE_EQ((256.0 - 4.0) / 256.0, g.bit_agreement());
    Agreement sum = g;
    sum += compare_features(a, a);
    EXPECT_DOUBLE_EQ(5.0 / 7.0, sum.keypoint_agreement()) << "pooled: (2 + 3) / (4 + 3)";
}

TEST(Thresholds, RangesForPeers) {
    const auto t = range_thresholds(60, 30, true);
    ASSERT_EQ(31u, t.size());
    EXPECT_EQ(0, t.front());
    EXPECT_EQ(60, t.back());
    const auto u = range_thresholds(10, 30, true);
    EXPECT_EQ(11u, u.size()) << "integer thresholds are deduplicated";
    EXPECT_EQ(10, u.back());
    EXPECT_DOUBLE_EQ(300.0, range_thresholds(300, 30, false)[30]);
}

TEST(EvalTool, QuickRunWritesEveryFileWithItsHeader) {
    std::system("rm -rf eval_quick");
    std::string err;
    ASSERT_EQ(0, run("--quick --out eval_quick", &err)) << err;
    const std::string d = "eval_quick/";
    const std::map<std::string, std::string> headers = {
        {"repeatability.csv", "condition,method,repeatability,keypoints"},
        {"error_analysis.csv",
         "variant,response_frac_bits,keypoint_agreement,descriptor_bit_agreement,recall_fixed,"
         "recall_float,precision_fixed,precision_float"},
        {"pairs.csv", "name,kind,image0,image1"},
    };
    for (const auto& [file, header] : headers) {
        const auto l = lines(d + file);
        ASSERT_GT(l.size(), 1u) << file;
        EXPECT_EQ(header, l[0]) << file;
    }
    const auto pairs = lines(d + "pairs.csv");
    std::set<std::string> names;
    for (std::size_t i = 1; i < pairs.size(); ++i) {
        std::stringstream ss(pairs[i]);
        std::string name, kind, im0, im1;
        std::getline(ss, name, ',');
        std::getline(ss, kind, ',');
        std::getline(ss, im0, ',');
        std::getline(ss, im1, ',');
        names.insert(name);
        EXPECT_TRUE(exists(d + im0)) << im0;
        EXPECT_TRUE(exists(d + im1)) << im1;
        const auto m = lines(d + "matches_" + name + ".csv");
        ASSERT_GT(m.size(), 1u) << name;
        EXPECT_EQ("method,x0,y0,x1,y1,correct", m[0]);
        if (kind == "trace") {
            const auto c = lines(d + "curves_" + name + ".csv");
            ASSERT_GT(c.size(), 129u) << name;
            EXPECT_EQ("method,threshold,recall,one_minus_precision,correct,false,correspondences",
                      c[0]);
            EXPECT_EQ(0u, c[1].find("fixed,0,")) << c[1];
            EXPECT_EQ(0u, c[129].find("fixed,128,")) << c[129];
        } else {
            ASSERT_EQ("stereo", kind);
            const auto s = lines(d + "stereo_" + name + ".csv");
            ASSERT_GT(s.size(), 4u) << name;
            EXPECT_EQ("method,parallel_check,precision,recall,matches,correct", s[0]);
            EXPECT_EQ(0u, s[1].find("fixed,0,")) << s[1];
            EXPECT_EQ(0u, s[2].find("fixed,1,")) << s[2];
        }
    }
    const std::set<std::string> expected = {"graf", "blur",       "viewpoint", "zoom_rotation",
                                            "jpeg", "brightness", "aloe",      "scene"};
    EXPECT_EQ(expected, names);
    std::ifstream s(d + "summary.json");
    std::stringstream ss;
    ss << s.rdbuf();
    for (const char* key : {"\"homography\"", "\"stereo\"", "\"error_analysis\"",
                            "\"precision_parallel\"", "\"repeatability\"", "\"zoom_rotation\""}) {
        EXPECT_NE(std::string::npos, ss.str().find(key)) << key;
    }
}

TEST(EvalTool, BadInputFailsWithOneLineAndWritesNothing) {
    std::system("rm -rf eval_bad && mkdir -p eval_nodata && touch eval_file");
    std::string err;
    EXPECT_NE(0, run("--quick --data eval_nodata --out eval_bad", &err));
    EXPECT_EQ(0u, err.find("binofeat-eval: error: cannot read image")) << err;
    EXPECT_EQ(std::string::npos, err.find('\n')) << err;
    EXPECT_FALSE(exists("eval_bad"));
    EXPECT_NE(0, run("--quick --out eval_file/sub", &err));
    EXPECT_EQ(0u, err.find("binofeat-eval: error: cannot create output directory")) << err;
    EXPECT_NE(0, run("--quick", &err));
    EXPECT_EQ("binofeat-eval: error: --out DIR is required", err);
    EXPECT_NE(0, run("--quick --out eval_bad --frobnicate", &err));
    EXPECT_EQ("binofeat-eval: error: unknown option '--frobnicate'", err);
    EXPECT_NE(0, run("--out eval_bad --aloe-threshold x", &err));
    EXPECT_EQ(0u, err.find("binofeat-eval: error: --aloe-threshold")) << err;
    EXPECT_FALSE(exists("eval_bad"));
}
