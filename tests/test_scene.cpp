#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "scene/scene.hpp"

namespace binofeat {
namespace {

double bilinear(const ImageU8& img, double x, double y) {
    const int x0 = std::min(static_cast<int>(std::floor(x)), img.width - 2);
    const int y0 = std::min(static_cast<int>(std::floor(y)), img.height - 2);
    const double a = x - x0, b = y - y0;
    return (1 - b) * ((1 - a) * img.at(x0, y0) + a * img.at(x0 + 1, y0)) +
           b * ((1 - a) * img.at(x0, y0 + 1) + a * img.at(x0 + 1, y0 + 1));
}

// Max - min of img over the (2r+1)^2 pixels around (x, y), or 255 if that leaves the image.
int local_range(const ImageU8& img, int x, int y, int r) {
    if (x < r || y < r || x + r >= img.width || y + r >= img.height) return 255;
    int lo = 255, hi = 0;
    for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
            lo = std::min<int>(lo, img.at(x + dx, y + dy));
            hi = std::max<int>(hi, img.at(x + dx, y + dy));
        }
    }
    return hi - lo;
}

// Compares `a` at random pixels with `b` at the ground-truth position (gx, gy) shifted by
// (bx, by) pixels. Returns the mean absolute difference; `flat_worst` gets the worst difference
// over pixels whose neighbourhoods are flat in both images.
struct Agreement {
    double mean = 0;
    double flat_worst = 0;
    int samples = 0, flat = 0;
};

template <typename GtFn>
Agreement agreement(const ImageU8& a, const ImageU8& b, GtFn gt, double bx, double by) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> ux(0, a.width - 1), uy(0, a.height - 1);
    Agreement r;
    double sum = 0;
    for (int tries = 0; tries < 200000 && r.samples < 4000; ++tries) {
        const int x = ux(rng), y = uy(rng);
        double gx, gy;
        if (!gt(x, y, gx, gy)) continue;
        gx += bx;
        gy += by;
        if (gx < 0 || gx > b.width - 1 || gy < 0 || gy > b.height - 1) continue;
        const double diff = std::abs(a.at(x, y) - bilinear(b, gx, gy));
        sum += diff;
        ++r.samples;
        const int rx = static_cast<int>(std::lround(gx)), ry = static_cast<int>(std::lround(gy));
        if (local_range(a, x, y, 2) <= 3 && local_range(b, rx, ry, 2) <= 3) {
            ++r.flat;
            r.flat_worst = std::max(r.flat_worst, diff);
        }
    }
    r.mean = sum / std::max(1, r.samples);
    return r;
}

Agreement stereo_agreement(const SceneFrame& f, double bx, double by = 0) {
    return agreement(
        f.left, f.right,
        [&](int x, int y, double& gx, double& gy) {
            const float d = f.disparity.at(x, y);
            gx = x - d;
            gy = y;
            return !std::isnan(d);
        },
        bx, by);
}

Agreement motion_agreement(const SceneFrame& f, const ImageU8& prev, double bx, double by = 0) {
    return agreement(
        f.left, prev,
        [&](int x, int y, double& gx, double& gy) {
            gx = f.prev_x.at(x, y);
            gy = f.prev_y.at(x, y);
            return !std::isnan(gx) && !std::isnan(gy);
        },
        bx, by);
}

int count_valid(const Plane<float>& p) {
    return static_cast<int>(
        std::count_if(p.data.begin(), p.data.end(), [](float v) { return !std::isnan(v); }));
}

TEST(Scene, Deterministic) {
    SceneParams p;
    p.noise_sigma = 2;
    const SceneFrame a = SceneGenerator(p).render(3);
    const SceneFrame b = SceneGenerator(p).render(3);
    EXPECT_EQ(a.left.data, b.left.data);
    EXPECT_EQ(a.right.data, b.right.data);
    EXPECT_EQ(0, std::memcmp(a.disparity.data.data(), b.disparity.data.data(),
                             a.disparity.data.size() * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(a.prev_x.data.data(), b.prev_x.data.data(),
                             a.prev_x.data.size() * sizeof(float)));
    p.seed = 2;
    EXPECT_NE(a.left.data, SceneGenerator(p).render(3).left.data);
}

TEST(Scene, ImagesDoNotDependOnHistoryOrGroundTruth) {
    SceneParams p;
    p.width = 128;
    p.height = 96;
    p.frames = 100;
    p.motion_z = 0;
    p.motion_x = 20;  // several new texture tiles per frame, so old ones get dropped
    p.rotation_deg = 0.5;
    const SceneGenerator fresh(p);
    const SceneFrame a = fresh.render(1);
    const SceneGenerator used(p);
    for (int k = 99; k >= 0; --k) (void)used.render(k, false);
    const SceneFrame b = used.render(1, false);
    EXPECT_EQ(a.left.data, b.left.data);
    EXPECT_EQ(a.right.data, b.right.data);
    EXPECT_TRUE(b.disparity.empty());
    EXPECT_TRUE(b.prev_x.empty());
    EXPECT_TRUE(b.prev_y.empty());
    const SceneGenerator copy = used;  // shares the texture cache
    EXPECT_EQ(copy.render(1).left.data, a.left.data);
}

TEST(Scene, MaxFrames) {
    SceneParams p;  // motion_z = 0.05: the nearest plane reaches 128 px after frame 13
    EXPECT_EQ(SceneGenerator::max_frames(p), 14);
    p.frames = 14;
    EXPECT_NO_THROW(SceneGenerator{p});
    p.frames = 15;
    EXPECT_THROW(SceneGenerator{p}, std::invalid_argument);
    p.motion_z = 0;
    EXPECT_EQ(SceneGenerator::max_frames(p), 1000000);
    p.zoom = 0.5;  // the focal length falls below 1 px after frame 8
    EXPECT_EQ(SceneGenerator::max_frames(p), 9);
    p.focal_px = 0.5;
    EXPECT_EQ(SceneGenerator::max_frames(p), 0);
}

TEST(Scene, Sizes) {
    SceneParams p;
    p.width = 100;
    p.height = 70;
    p.frames = 2;
    const SceneGenerator gen(p);
    for (int k = 0; k < 2; ++k) {
        const SceneFrame f = gen.render(k);
        for (const auto* img : {&f.left, &f.right}) {
            EXPECT_EQ(img->width, 100);
            EXPECT_EQ(img->height, 70);
            EXPECT_EQ(img->data.size(), 7000u);
        }
        for (const auto* gt : {&f.disparity, &f.prev_x, &f.prev_y}) {
            EXPECT_EQ(gt->width, 100);
            EXPECT_EQ(gt->height, 70);
            EXPECT_EQ(gt->data.size(), 7000u);
        }
        EXPECT_EQ(count_valid(f.prev_x), k == 0 ? 0 : count_valid(f.prev_y));
    }
    EXPECT_THROW(gen.render(-1), std::out_of_range);
    EXPECT_THROW(gen.render(2), std::out_of_range);
}

TEST(Scene, DisparityIsPiecewiseConstantAndInRange) {
    const SceneGenerator gen{SceneParams{}};
    for (int k : {0, 9}) {
        const SceneFrame f = gen.render(k);
        std::set<float> values;
        for (float d : f.disparity.data) {
            if (std::isnan(d)) continue;
            EXPECT_GE(d, 0.0f);
            EXPECT_LE(d, 128.0f);
            values.insert(d);
        }
        EXPECT_GE(values.size(), 3u);
        EXPECT_LE(values.size(), 5u);  // one value per plane
        EXPECT_GE(*values.begin(), 5.0f);
        const int valid = count_valid(f.disparity);
        const int total = static_cast<int>(f.disparity.data.size());
        EXPECT_GT(valid, total * 3 / 4);
        EXPECT_LT(valid, total);                        // occlusions and the left border exist
        for (int y = 0; y < f.disparity.height; ++y) {  // points that leave the right image
            for (int x = 0; x < f.disparity.width; ++x) {
                const float d = f.disparity.at(x, y);
                if (!std::isnan(d)) {
                    EXPECT_GE(x - d, 0.0f);
                }
            }
        }
    }
}

TEST(Scene, StereoGroundTruthMatchesImages) {
    SceneParams p;
    p.rotation_deg = 1.5;
    p.zoom = 1.02;
    const SceneGenerator gen(p);
    for (int k : {0, 4}) {
        const SceneFrame f = gen.render(k);
        const Agreement good = stereo_agreement(f, 0.0);
        EXPECT_GE(good.samples, 4000);
        EXPECT_GE(good.flat, 100);
        EXPECT_LE(good.flat_worst, 2.0);
        EXPECT_LT(good.mean, 1.2);
        // The ground truth is the best sub-pixel fit: shifting it a quarter pixel fits worse.
        for (double b : {-0.25, 0.25}) {
            EXPECT_GT(stereo_agreement(f, b).mean, good.mean + 0.2);
            EXPECT_GT(stereo_agreement(f, 0, b).mean, good.mean + 0.2);
        }
        EXPECT_GT(stereo_agreement(f, 1.5).mean, 3 * good.mean);
    }
}

TEST(Scene, MotionGroundTruthMatchesImages) {
    SceneParams defaults;
    SceneParams moving;
    moving.motion_x = -0.03;
    moving.motion_y = 0.02;
    moving.motion_z = -0.04;
    moving.rotation_deg = 2.0;
    moving.zoom = 1.03;
    for (const SceneParams& p : {defaults, moving}) {
        const SceneGenerator gen(p);
        for (int k : {1, 7}) {
            const SceneFrame f = gen.render(k);
            const ImageU8 prev = gen.render(k - 1).left;
            const Agreement good = motion_agreement(f, prev, 0.0);
            EXPECT_GT(count_valid(f.prev_x), static_cast<int>(f.prev_x.data.size()) * 3 / 4);
            EXPECT_GE(good.samples, 4000);
            EXPECT_GE(good.flat, 100);
            EXPECT_LE(good.flat_worst, 2.0);
            EXPECT_LT(good.mean, 1.5);
            for (double b : {-0.25, 0.25}) {
                EXPECT_GT(motion_agreement(f, prev, b).mean, good.mean + 0.15);
                EXPECT_GT(motion_agreement(f, prev, 0, b).mean, good.mean + 0.15);
            }
            EXPECT_GT(motion_agreement(f, prev, 1.5).mean, 3 * good.mean);
        }
    }
}

TEST(Scene, DegradationsChangeImagesNotGroundTruth) {
    SceneParams clean;
    const SceneFrame c = SceneGenerator(clean).render(2);
    SceneParams bright = clean;
    bright.brightness_step = 10;
    const SceneFrame b = SceneGenerator(bright).render(2);
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < c.left.data.size(); ++i) {
        if (c.left.data[i] < 200) {
            sum += b.left.data[i] - c.left.data[i];
            ++n;
        }
    }
    EXPECT_NEAR(sum / n, 20.0, 0.6);
    for (int variant = 0; variant < 3; ++variant) {
        SceneParams p = clean;
        if (variant == 0) p.blur_sigma = 1.5;
        if (variant == 1) p.noise_sigma = 2;
        if (variant == 2) p.jpeg_quality = 50;
        const SceneFrame d = SceneGenerator(p).render(2);
        EXPECT_NE(d.left.data, c.left.data);
        EXPECT_NE(d.right.data, c.right.data);
        EXPECT_EQ(0, std::memcmp(d.disparity.data.data(), c.disparity.data.data(),
                                 c.disparity.data.size() * sizeof(float)));
        EXPECT_EQ(0, std::memcmp(d.prev_y.data.data(), c.prev_y.data.data(),
                                 c.prev_y.data.size() * sizeof(float)));
    }
}

TEST(Scene, RejectsImpossibleParameters) {
    auto rejects = [](void (*change)(SceneParams&)) {
        SceneParams p;
        change(p);
        EXPECT_THROW(SceneGenerator{p}, std::invalid_argument);
    };
    rejects([](SceneParams& p) { p.width = 63; });
    rejects([](SceneParams& p) { p.height = 10; });
    rejects([](SceneParams& p) { p.frames = 0; });
    rejects([](SceneParams& p) { p.focal_px = 0; });
    rejects([](SceneParams& p) { p.focal_px = -100; });
    rejects([](SceneParams& p) { p.baseline = 0; });
    rejects([](SceneParams& p) { p.motion_x = NAN; });
    rejects([](SceneParams& p) { p.rotation_deg = INFINITY; });
    rejects([](SceneParams& p) { p.zoom = 0; });
    rejects([](SceneParams& p) { p.blur_sigma = -1; });
    rejects([](SceneParams& p) { p.noise_sigma = -1; });
    rejects([](SceneParams& p) { p.jpeg_quality = -1; });
    rejects([](SceneParams& p) { p.jpeg_quality = 101; });
    rejects([](SceneParams& p) { p.motion_z = 0.1; });  // nearest plane above 128 px disparity
    rejects([](SceneParams& p) { p.motion_z = 0.5; });  // camera passes the nearest plane
    rejects([](SceneParams& p) { p.zoom = 1.5; });
    try {
        SceneParams p;
        p.jpeg_quality = 101;
        SceneGenerator gen(p);
        ADD_FAILURE() << "no throw";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("jpeg_quality"), std::string::npos);
    }
    SceneParams edge;
    edge.width = edge.height = 64;
    edge.frames = 1;
    edge.jpeg_quality = 100;
    EXPECT_NO_THROW(SceneGenerator{edge}.render(0));
}

TEST(Scene, ApplyHomography) {
    const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double ox = -1, oy = -1;
    ASSERT_TRUE(apply_homography(identity, 3.5, -2, ox, oy));
    EXPECT_DOUBLE_EQ(ox, 3.5);
    EXPECT_DOUBLE_EQ(oy, -2);
    const double affine[9] = {2, 0, 10, 0, 3, -5, 0, 0, 1};
    ASSERT_TRUE(apply_homography(affine, 1, 2, ox, oy));
    EXPECT_DOUBLE_EQ(ox, 12);
    EXPECT_DOUBLE_EQ(oy, 1);
    const double projective[9] = {1, 0, 0, 0, 1, 0, 0.01, 0, 1};
    ASSERT_TRUE(apply_homography(projective, 100, 50, ox, oy));
    EXPECT_DOUBLE_EQ(ox, 50);
    EXPECT_DOUBLE_EQ(oy, 25);
    ox = oy = 7;
    EXPECT_FALSE(apply_homography(projective, -100, 50, ox, oy));  // w = 0
    EXPECT_EQ(ox, 7);
    EXPECT_EQ(oy, 7);
}

// The same scene on every build: a checksum (FNV-1a over the left and right pixels) of the
// first generated frames at the simulator's default settings, checked in. A build that
// contracts floating point into FMA, or a library that rounds differently, changes it (CI
// runs this in the -march=native build and in the generic sanitizer build). After an intended
// change to the generator, put the printed value here.
TEST(Scene, SameFramesOnEveryBuild) {
    SceneParams p;  // binofeat-sim's scene: the defaults with a gentle motion
    p.motion_x = 0.01;
    p.motion_z = 0.01;
    std::uint64_t h = 1469598103934665603ull;
    for (int n = 0; n < 3; ++n) {
        const SceneFrame f = SceneGenerator(p).render(n);
        for (const auto* img : {&f.left, &f.right})
            for (std::uint8_t v : img->data) h = (h ^ v) * 1099511628211ull;
    }
    EXPECT_EQ(0x3d1e24442dcf2e53ull, h) << "checksum 0x" << std::hex << h;
}

}  // namespace
}  // namespace binofeat
