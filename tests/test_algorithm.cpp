// The reference algorithm against OpenCV where OpenCV computes the same thing, and against
// direct (slow, independent) evaluations of the definitions in docs/algorithm.md.
#include <gtest/gtest.h>

#include <fstream>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <sstream>

#include "algorithm/extractor.hpp"
#include "algorithm/kernels.hpp"
#include "algorithm/match.hpp"
#include "io/algo_params.hpp"
#include "io/io.hpp"
#include "io/params.hpp"

using namespace binofeat;

namespace {

const std::string kData = BINOFEAT_DATA;

ImageU8 left01() {
    return load_grey(kData + "/left01.jpg");
}

cv::Mat as_mat(const ImageU8& img) {
    return cv::Mat(img.height, img.width, CV_8U, const_cast<std::uint8_t*>(img.data.data()));
}

// Weight of pixel offset (dx, dy) in a filter, straight from SPEC.md's box definitions.
int weight(const HessianGeometry& g, int which, int dx, int dy) {
    auto in = [](const Box& b, int x, int y) {
        return x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1;
    };
    const int L = g.side, l = g.lobe, c = (L - 1) / 2;
    if (which == 0 || which == 1) {  // Dxx, Dyy (Dyy: exchange x and y)
        const int u = which == 0 ? dx : dy, v = which == 0 ? dy : dx;
        if (v < -(l - 1) || v >= l || u < -c || u > c) return 0;
        return (u >= -c + l && u < -c + 2 * l) ? -2 : 1;
    }
    for (int i = 0; i < 4; ++i) {
        if (in(g.dxy[i], dx, dy)) return i < 2 ? 1 : -1;
    }
    return 0;
}

}  // namespace

TEST(Integral, EqualsOpenCv) {
    const ImageU8 img = left01();
    const auto I = integral_image(img, 28);
    cv::Mat ref;
    cv::integral(as_mat(img), ref, CV_32S);
    ASSERT_EQ(ref.cols, I.width);
    ASSERT_EQ(ref.rows, I.height);
    for (int y = 0; y < I.height; ++y) {
        for (int x = 0; x < I.width; ++x) {
            ASSERT_EQ(static_cast<std::uint32_t>(ref.at<int>(y, x)), I.at(x, y)) << x << "," << y;
        }
    }
}

TEST(BoxSum, SmoothingEqualsUnnormalisedBoxFilter) {
    const ImageU8 img = left01();
    const auto I = integral_image(img, 28);
    cv::Mat ref;
    cv::boxFilter(as_mat(img), ref, CV_32S, cv::Size(9, 9), cv::Point(-1, -1), false);
    const std::uint32_t mask = integral_mask(28);
    for (int y = 4; y < img.height - 4; ++y) {
        for (int x = 4; x < img.width - 4; ++x) {
            ASSERT_EQ(static_cast<std::uint32_t>(ref.at<int>(y, x)), smooth_sum(I, x, y, mask));
        }
    }
}

TEST(Hessian, BoxResponsesEqualDirectSums) {
    const ImageU8 img = left01();
    const auto I = integral_image(img, 28);
    std::mt19937 rng(7);
    for (int s = 0; s < kScales; ++s) {
        const HessianGeometry g = hessian_geometry(s);
        const int c = (g.side - 1) / 2;
        for (int n = 0; n < 40; ++n) {
            const int x = c + static_cast<int>(rng() % (img.width - 2 * c));
            const int y = c + static_cast<int>(rng() % (img.height - 2 * c));
            std::int64_t direct[3] = {0, 0, 0};
            for (int dy = -c; dy <= c; ++dy) {
                for (int dx = -c; dx <= c; ++dx) {
                    for (int k = 0; k < 3; ++k)
                        direct[k] += weight(g, k, dx, dy) * img.at(x + dx, y + dy);
                }
            }
            const RawResponse r = raw_response(I, x, y, g, integral_mask(28));
            ASSERT_EQ(direct[0], r.dxx) << "scale " << s;
            ASSERT_EQ(direct[1], r.dyy) << "scale " << s;
            ASSERT_EQ(direct[2], r.dxy) << "scale " << s;
        }
    }
}

TEST(Hessian, FilterShapes) {
    for (int s = 0; s < kScales; ++s) {
        const HessianGeometry g = hessian_geometry(s);
        int sum[3] = {0, 0, 0}, nonzero[3] = {0, 0, 0};
        const int c = (g.side - 1) / 2;
        for (int dy = -c; dy <= c; ++dy) {
            for (int dx = -c; dx <= c; ++dx) {
                for (int k = 0; k < 3; ++k) {
                    sum[k] += weight(g, k, dx, dy);
                    nonzero[k] += weight(g, k, dx, dy) != 0;
                }
            }
        }
        const int l = g.lobe;
        for (int k = 0; k < 3; ++k) EXPECT_EQ(0, sum[k]) << "filters have zero mean";
        EXPECT_EQ(3 * l * (2 * l - 1), nonzero[0]);
        EXPECT_EQ(4 * l * l, nonzero[2]);
    }
}

// Key points from the streaming extractor against a brute-force evaluation of the definition:
// det(H) of every pixel and scale from the whole integral image, then 26-neighbour NMS.
class KeyPointRule : public ::testing::TestWithParam<Datapath> {};

TEST_P(KeyPointRule, KeyPointsAreExactlyTheThresholdedLocalMaxima) {
    const ImageU8 img = left01();
    ExtractorParams p;
    p.datapath = GetParam();
    const auto I = integral_image(img, p.fx.integral_bits);
    const FixedConstants k = fixed_constants(p);
    const int W = img.width, H = img.height, m = (kMaxFilterSide - 1) / 2;
    std::vector<double> det(static_cast<std::size_t>(kScales) * W * H, 0.0);
    auto at = [&](int s, int x, int y) -> double& {
        return det[(static_cast<std::size_t>(s) * H + y) * W + x];
    };
    for (int s = 0; s < kScales; ++s) {
        const HessianGeometry g = hessian_geometry(s);
        for (int y = m; y < H - m; ++y) {
            for (int x = m; x < W - m; ++x) {
                const RawResponse r = raw_response(I, x, y, g, integral_mask(p.fx.integral_bits));
                at(s, x, y) = p.datapath == Datapath::Fixed
                                  ? static_cast<double>(fixed_det(r, s, k))
                                  : float_det(r, s, p.omega);
            }
        }
    }
    const double thr =
        p.datapath == Datapath::Fixed ? static_cast<double>(k.threshold_q) : p.threshold;
    std::set<std::pair<int, int>> expected;
    for (int y = kBorder; y < H - kBorder; ++y) {
        for (int x = kBorder; x < W - kBorder; ++x) {
            for (int s = 1; s < kScales - 1; ++s) {
                const double v = at(s, x, y);
                bool max = v > thr;
                for (int ds = -1; ds <= 1 && max; ++ds)
                    for (int dy = -1; dy <= 1 && max; ++dy)
                        for (int dx = -1; dx <= 1 && max; ++dx)
                            if (ds || dy || dx) max = v > at(s + ds, x + dx, y + dy);
                if (max) expected.insert({y, x});
            }
        }
    }
    const auto features = extract(img, p);
    std::set<std::pair<int, int>> got;
    std::pair<int, int> last{-1, -1};
    for (const auto& f : features) {
        const std::pair<int, int> key{f.y, f.x};
        EXPECT_LT(last, key) << "raster order";
        last = key;
        got.insert(key);
        EXPECT_GE(f.scale, 1);
        EXPECT_LE(f.scale, kScales - 2);
    }
    EXPECT_GT(got.size(), 100u);
    EXPECT_EQ(expected, got);
}

INSTANTIATE_TEST_SUITE_P(Datapaths, KeyPointRule,
                         ::testing::Values(Datapath::Fixed, Datapath::Float));

TEST(Extractor, NarrowIntegralWordWrapsWithoutChangingResults) {
    const ImageU8 img = left01();
    ExtractorParams wide, narrow;
    narrow.fx.integral_bits = 21;  // 640x480x255 overflows 21 bits; box sums of side 51 do not
    EXPECT_EQ(extract(img, wide), extract(img, narrow));
}

TEST(Extractor, DescriptorsRecomputeFromShippedPatternAndImage) {
    const ImageU8 img = left01();
    std::ifstream csv(std::string(BINOFEAT_SOURCE_DIR) + "/docs/brief_pattern.csv");
    ASSERT_TRUE(csv) << "docs/brief_pattern.csv";
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ("pair,x1,y1,x2,y2", line);
    BriefPattern shipped{};
    int n = 0;
    while (std::getline(csv, line)) {
        std::istringstream is(line);
        int i;
        char c;
        BriefPair p{};
        is >> i >> c >> p.x1 >> c >> p.y1 >> c >> p.x2 >> c >> p.y2;
        ASSERT_EQ(n, i);
        for (int v : {p.x1, p.y1, p.x2, p.y2}) {
            EXPECT_GE(v, -kBriefRadius);
            EXPECT_LE(v, kBriefRadius);
        }
        shipped[n++] = p;
    }
    ASSERT_EQ(kBriefPairs, n);
    for (int i = 0; i < kBriefPairs; ++i) {
        EXPECT_EQ(default_brief_pattern()[i].x1, shipped[i].x1);
        EXPECT_EQ(default_brief_pattern()[i].y2, shipped[i].y2);
    }
    const auto features = extract(img, ExtractorParams{});
    ASSERT_FALSE(features.empty());
    for (const auto& f : features) {
        ASSERT_EQ(describe_direct(img, f.x, f.y, shipped), f.descriptor) << f.x << "," << f.y;
    }
}

TEST(Extractor, FixedAndFloatAgreeOnMostKeyPoints) {
    const ImageU8 img = load_grey(kData + "/aloeL.jpg");
    ExtractorParams fx, fl;
    fl.datapath = Datapath::Float;
    const auto a = extract(img, fx);
    const auto b = extract(img, fl);
    std::set<std::pair<int, int>> sa, sb;
    for (const auto& f : a) sa.insert({f.x, f.y});
    for (const auto& f : b) sb.insert({f.x, f.y});
    std::size_t common = 0;
    for (const auto& p : sa) common += sb.count(p);
    const double agreement = static_cast<double>(common) / std::max(sa.size(), sb.size());
    std::printf("fixed %zu, float %zu, common %zu, agreement %.4f\n", sa.size(), sb.size(), common,
                agreement);
    EXPECT_GT(agreement, 0.95);
}

TEST(Match, DistancesAndIndicesEqualBfMatcher) {
    const auto a = extract(left01(), ExtractorParams{});
    const auto b = extract(load_grey(kData + "/right01.jpg"), ExtractorParams{});
    ASSERT_GT(a.size(), 50u);
    ASSERT_GT(b.size(), 50u);
    auto to_mat = [](const std::vector<Feature>& fs) {
        cv::Mat m(static_cast<int>(fs.size()), 16, CV_8U);
        for (int i = 0; i < m.rows; ++i) {
            for (int j = 0; j < 8; ++j) {
                m.at<std::uint8_t>(i, j) =
                    static_cast<std::uint8_t>(fs[i].descriptor.hi >> (56 - 8 * j));
                m.at<std::uint8_t>(i, 8 + j) =
                    static_cast<std::uint8_t>(fs[i].descriptor.lo >> (56 - 8 * j));
            }
        }
        return m;
    };
    cv::BFMatcher bf(cv::NORM_HAMMING);
    std::vector<std::vector<cv::DMatch>> knn;
    bf.knnMatch(to_mat(a), to_mat(b), knn, 2);
    MatchParams open;
    open.hamming_threshold = 128;
    open.parallel_tolerance = 1023;
    open.max_disparity = 1023;
    // Trace kind: no parallel check, so every query yields a result.
    const auto ours = match_all(a, b, MatchKind::Trace, 0, open);
    ASSERT_EQ(a.size(), ours.size());
    int unique = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(static_cast<int>(knn[i][0].distance), ours[i].distance);
        if (knn[i].size() > 1 && knn[i][1].distance > knn[i][0].distance) {
            const auto& t = b[static_cast<std::size_t>(knn[i][0].trainIdx)];
            EXPECT_EQ(t.x, ours[i].x1);
            EXPECT_EQ(t.y, ours[i].y1);
            ++unique;
        }
    }
    EXPECT_GT(unique, 10);
}

TEST(Match, FirstMinimumWinsAndChecksAreInclusive) {
    auto feat = [](int x, int y, std::uint64_t hi) {
        Feature f;
        f.x = x;
        f.y = y;
        f.descriptor.hi = hi;
        return f;
    };
    const Feature q = feat(100, 50, 0);
    const std::vector<Feature> cands = {feat(1, 1, 0xFF), feat(95, 51, 0x3), feat(90, 50, 0x5),
                                        feat(99, 52, 0x7)};
    MatchParams p;
    p.hamming_threshold = 2;
    p.parallel_tolerance = 1;
    p.max_disparity = 5;
    auto m = match_all({q}, cands, MatchKind::Stereo, 3, p);
    ASSERT_EQ(1u, m.size());
    EXPECT_EQ(95, m[0].x1) << "equal distances: the earliest candidate wins";
    EXPECT_EQ(2, m[0].distance);
    EXPECT_EQ(3, m[0].frame);
    p.hamming_threshold = 1;
    EXPECT_TRUE(match_all({q}, cands, MatchKind::Stereo, 0, p).empty()) << "distance 2 > 1";
    EXPECT_TRUE(passes_parallel(10, 5, 5, 6, {0, 1, 5}));
    EXPECT_FALSE(passes_parallel(10, 5, 5, 7, {0, 1, 5}));
    EXPECT_FALSE(passes_parallel(10, 5, 4, 5, {0, 1, 5}));
    EXPECT_FALSE(passes_parallel(10, 5, 11, 5, {0, 1, 5})) << "negative disparity";
    EXPECT_TRUE(passes_parallel(10, 5, 10, 5, {0, 0, 0}));
}

TEST(RecordCap, KeepsTheFirstRecordsAndCountsTheRest) {
    std::vector<Feature> fs(10);
    for (int i = 0; i < 10; ++i) fs[i].x = i;
    EXPECT_EQ(0u, apply_record_cap(fs, 10));
    EXPECT_EQ(3u, apply_record_cap(fs, 7));
    ASSERT_EQ(7u, fs.size());
    EXPECT_EQ(6, fs.back().x);
}

TEST(Params, BadValuesAreRejectedWithTheirName) {
    AlgoParams p;
    ParamTable t;
    std::string dp;
    register_params(t, p, dp);
    t.set("algo.threshold", "12.5");
    EXPECT_EQ(12.5, p.extractor.threshold);
    auto message = [&](const std::string& kv) {
        try {
            t.set_assignment(kv);
        } catch (const ParamError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(std::string::npos, message("algo.nope=1").find("algo.nope"));
    EXPECT_NE(std::string::npos, message("algo.hamming_threshold=129").find("out of range"));
    EXPECT_NE(std::string::npos, message("algo.max_records=1.5").find("integer"));
    EXPECT_NE(std::string::npos, message("algo.datapath=double").find("fixed|float"));
    EXPECT_THROW(validate(p, 56, 480), ParamError);
    EXPECT_NO_THROW(validate(p, 57, 57));
}

// The vector kernels (rows at a time, Highway) against the one-pixel-at-a-time reference: the same
// key points, descriptors and responses, emitted after the same rows, for every datapath and a
// spread of thresholds, integral widths and image sizes (odd widths exercise the vector tails).
TEST(Extractor, VectorKernelsEqualTheReferenceRowByRow) {
    std::mt19937 rng(7);
    auto noise = [&](int w, int h, int blur) {
        ImageU8 img(w, h);
        std::uniform_int_distribution<int> u(0, 255);
        for (auto& p : img.data) p = static_cast<std::uint8_t>(u(rng));
        if (blur > 0) {
            cv::Mat m = as_mat(img);
            cv::GaussianBlur(m.clone(), m, cv::Size(0, 0), blur);
        }
        return img;
    };
    // The full-size images with the default format and threshold; the small ones (cheap enough
    // for the sanitized build) with every combination.
    // Bright noise (128..255): its integral words really wrap where the image's sum passes the
    // word, so the regrouped strips must extend their sign (det_row_unwrapped): at the default
    // 28 bits for 1500x1200, at 22 bits for 231x131 (at 21 bits the box-by-box masked path).
    const auto bright = [&](int w, int h) {
        ImageU8 img = noise(w, h, 2);
        for (auto& p : img.data) p = static_cast<std::uint8_t>(128 + p / 2);
        return img;
    };
    const auto sum = [](const ImageU8& img) {
        return std::accumulate(img.data.begin(), img.data.end(), std::uint64_t{0});
    };
    const std::vector<ImageU8> large = {left01(), load_grey(kData + "/aloeL.jpg"),
                                        bright(1500, 1200)};
    const std::vector<ImageU8> small = {noise(57, 61, 0), noise(203, 117, 2), noise(130, 90, 1),
                                        ImageU8(80, 70, 128), bright(231, 131)};
    ASSERT_GT(sum(large.back()), (std::uint64_t{1} << 28) + (std::uint64_t{1} << 26));
    ASSERT_GT(sum(small.back()), (std::uint64_t{1} << 22) + (std::uint64_t{1} << 20));
    std::size_t total = 0;
    for (const Datapath dp : {Datapath::Fixed, Datapath::Float}) {
        for (const double threshold : {150.0, 1.0, 4000.0}) {
            for (const int bits : {28, 21, 22, 24, 32, 0, -1}) {
                std::vector<ImageU8> images = small;
                if (threshold == 150.0 && bits == 28)
                    images.insert(images.end(), large.begin(), large.end());
                ExtractorParams p;
                p.datapath = dp;
                p.threshold = threshold;
                p.fx.integral_bits = bits;
                if (bits == 0) {  // the widest format the parameters allow
                    p.fx = {32, 30, 12, 16};
                    p.omega = 2.0;
                    p.threshold = threshold * 50;
                }
                if (bits == -1) p.fx = {28, 12, 12, 10};  // normalising shifts by 0
                for (const ImageU8& img : images) {
                    Extractor ref(img.width, img.height, p, default_brief_pattern(),
                                  Extractor::Kernels::Reference);
                    Extractor vec(img.width, img.height, p, default_brief_pattern(),
                                  Extractor::Kernels::Vector);
                    for (int pass = 0; pass < 2; ++pass) {  // a second image through the same
                        for (int y = 0; y < img.height; ++y) {
                            std::vector<Feature> a, b;
                            ref.push_row(img.row(y), a);
                            vec.push_row(img.row(y), b);
                            ASSERT_EQ(a, b) << img.width << "x" << img.height << " row " << y
                                            << " threshold " << threshold << " bits " << bits;
                            total += a.size();
                        }
                    }
                }
            }
        }
    }
    EXPECT_GT(total, 2000u);  // the comparison saw key points, not empty rows
}

// offer_all() against offer() one candidate at a time: the same best index (the first minimum),
// distances and second-smallest distance, with many ties, a lone candidate and none.
TEST(Match, OfferAllEqualsOfferingOneAtATime) {
    std::mt19937_64 rng(3);
    for (const std::size_t n : {0u, 1u, 2u, 7u, 64u, 333u}) {
        for (const int pool : {2, 5, 1000}) {
            std::vector<Descriptor> kinds(static_cast<std::size_t>(pool));
            for (auto& k : kinds) k = {rng(), rng()};
            std::vector<Feature> candidates(n);
            for (std::size_t j = 0; j < n; ++j) {
                candidates[j].descriptor = kinds[rng() % kinds.size()];
                candidates[j].x = static_cast<int>(j);
                candidates[j].y = static_cast<int>(rng() % 480);
            }
            const CandidateTable table(candidates);
            for (int q = 0; q < 20; ++q) {
                Feature query;
                query.descriptor = q % 2 ? kinds[rng() % kinds.size()] : Descriptor{rng(), rng()};
                MatchCore one, all;
                one.load(query);
                for (const Feature& c : candidates) one.offer(c);
                all.load(query);
                all.offer_all(table);
                ASSERT_EQ(one.has_best(), all.has_best());
                EXPECT_EQ(one.best_index(), all.best_index()) << n << " " << pool;
                EXPECT_EQ(one.best_distance(), all.best_distance());
                EXPECT_EQ(one.second_distance(), all.second_distance());
                EXPECT_EQ(one.best_x(), all.best_x());
                EXPECT_EQ(one.best_y(), all.best_y());
            }
        }
    }
}
