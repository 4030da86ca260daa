// The work done ahead of the simulation (src/io/frame_work.hpp): the frames it reads are the
// source's, what it expects is the Extractor's on the rectified frame, and the CheckedExtractor
// gives the Extractor's output on the rows pushed whatever the expected image holds.
#include <gtest/gtest.h>

#include "io/calibration.hpp"
#include "io/frame_work.hpp"
#include "scene/scene.hpp"

namespace binofeat {
namespace {

SceneParams scene(int w, int h) {
    SceneParams p;
    p.width = w;
    p.height = h;
    p.motion_x = 0.01;
    p.motion_z = 0.01;
    return p;
}

const RectifyMap* const kNoMaps[2] = {nullptr, nullptr};

TEST(FrameWork, ReadsTheSourcesFramesAheadInAnyOrderAsked) {
    auto inner = make_scene_source(scene(160, 120), 2);
    auto check = make_scene_source(scene(160, 120), 2);
    FrameWork work(*inner, kNoMaps, ExtractorParams{}, false, 2);
    FrameSource& src = work.source();
    EXPECT_EQ(160, src.width());
    EXPECT_EQ(2, src.cameras());
    // In order, with gaps, and back behind the read-ahead window.
    for (int n : {0, 1, 2, 5, 6, 20, 3, 21, 40, 41, 0}) {
        for (int c = 0; c < 2; ++c)
            EXPECT_EQ(check->frame(c, n).data, src.frame(c, n).data)
                << "camera " << c << " frame " << n;
    }
    EXPECT_TRUE(src.has_frame(1000));
}

// With an end, nothing is read ahead from it on, and a frame asked for there is still served
// (read when asked), whatever the order.
TEST(FrameWork, AFrameAtOrPastTheEndIsReadWhenAsked) {
    auto inner = make_scene_source(scene(160, 120), 2);
    auto check = make_scene_source(scene(160, 120), 2);
    FrameWork work(*inner, kNoMaps, ExtractorParams{}, true, 2, 4, 3);
    for (int n : {0, 1, 2, 3, 4, 7, 2, 5}) {
        for (int c = 0; c < 2; ++c)
            EXPECT_EQ(check->frame(c, n).data, work.source().frame(c, n).data) << n;
        if (n >= 3) {
            EXPECT_EQ(nullptr, work.expected(0, n)) << "not worked on: " << n;
        }
    }
}

TEST(FrameWork, ExpectsTheExtractorOnTheRectifiedFrame) {
    const int w = 640, h = 480;
    const StereoMaps maps =
        load_stereo_maps(BINOFEAT_SOURCE_DIR "/configs/opencv_stereo_calib.yml", w, h, 8);
    const RectifyMap identity = RectifyMap::identity(w, h, 8);
    auto inner = make_scene_source(scene(w, h), 2);
    auto check = make_scene_source(scene(w, h), 2);
    ExtractorParams p;
    for (const RectifyMap* left : {&identity, &maps.left}) {
        const RectifyMap* m[2] = {left, &maps.right};
        FrameWork work(*inner, m, p, true, 2);
        for (int n = 0; n < 3; ++n) {
            work.source().frame(0, n);
            for (int c = 0; c < 2; ++c) {
                const auto x = work.expected(c, n);
                ASSERT_TRUE(x) << n;
                const ImageU8 rect = remap(check->frame(c, n), *m[c]);
                EXPECT_EQ(rect.data, x->rectified->data);
                const std::vector<Feature> want = extract(rect, p);
                EXPECT_TRUE(want == x->features);
                EXPECT_EQ(want.size(), x->row_end.back());
            }
        }
        EXPECT_EQ(nullptr, work.expected(0, 500)) << "a frame not read ahead";
    }
}

// A sequence that repeats (its period known) is read and extracted once per distinct frame: the
// second visit of a frame serves the first visit's image and expected key points, which are
// the source's and the Extractor's.
TEST(FrameWork, ARepeatingSequenceIsWorkedOnOncePerDistinctFrame) {
    auto inner = make_scene_source(scene(160, 120), 2);
    auto check = make_scene_source(scene(160, 120), 2);
    const int period = SceneGenerator::max_frames(scene(160, 120));
    ASSERT_GT(period, 4);
    EXPECT_EQ(1, inner->frame_key(period + 1));
    EXPECT_EQ(-1, inner->frame_key(-1));
    FrameWork work(*inner, kNoMaps, ExtractorParams{}, true, 2);
    std::shared_ptr<const ExpectedImage> first[2];
    for (int n = 0; n < period + 3; ++n) {
        for (int c = 0; c < 2; ++c) {
            const ImageU8& img = work.source().frame(c, n);
            ASSERT_EQ(check->frame(c, n).data, img.data) << n;
            const auto x = work.expected(c, n);
            ASSERT_TRUE(x) << n;
            EXPECT_TRUE(extract(img, ExtractorParams{}) == x->features) << n;
            if (n == 1) first[c] = x;
            if (n == period + 1) {
                EXPECT_EQ(first[c], x) << "frame 1 again, camera " << c;
            }
        }
    }
}

// The features the CheckedExtractor gives for `img` when told to expect `x`.
std::vector<Feature> checked(const ImageU8& img, std::shared_ptr<const ExpectedImage> x,
                             std::uint64_t* from_expected = nullptr) {
    CheckedExtractor ex(img.width, img.height, ExtractorParams{});
    std::vector<Feature> out;
    for (int pass = 0; pass < 2; ++pass) {  // twice: the second image starts clean
        out.clear();
        ex.start_image(x);
        for (int y = 0; y < img.height; ++y) ex.push_row(img.row(y), out);
    }
    if (from_expected) *from_expected = ex.rows_expected() / 2;
    return out;
}

std::shared_ptr<ExpectedImage> expect(const ImageU8& img) {
    auto x = std::make_shared<ExpectedImage>();
    x->rectified = std::make_shared<const ImageU8>(img);
    Extractor ex(img.width, img.height, ExtractorParams{});
    for (int y = 0; y < img.height; ++y) {
        ex.push_row(img.row(y), x->features);
        x->row_end.push_back(static_cast<std::uint32_t>(x->features.size()));
    }
    return x;
}

bool same(const std::vector<Feature>& a, const std::vector<Feature>& b) {
    return a == b;
}

TEST(CheckedExtractor, TakesTheExpectedRowsOnlyWhileTheyAreTheRowsPushed) {
    const ImageU8 img = SceneGenerator(scene(320, 240)).render(2).left;
    const std::vector<Feature> want = extract(img, ExtractorParams{});
    ASSERT_GT(want.size(), 50u);
    std::uint64_t rows = 0;
    // As expected: every row from the expected image.
    EXPECT_TRUE(same(want, checked(img, expect(img), &rows)));
    EXPECT_EQ(240u, rows);
    // Nothing expected.
    EXPECT_TRUE(same(want, checked(img, nullptr, &rows)));
    EXPECT_EQ(0u, rows);
    // The expected image differs from row 100 on (a lost line, an overwritten bank): the rows
    // before come from it, the rest are extracted; the key points are still the image's.
    ImageU8 other = img;
    for (int x = 0; x < other.width; ++x) other.row(100)[x] ^= 0x5a;
    EXPECT_TRUE(same(want, checked(img, expect(other), &rows)));
    EXPECT_EQ(100u, rows);
    // An expected image whose key points are wrong after the differing row changes nothing.
    auto wrong = expect(other);
    for (Feature& f : wrong->features) f.response = -1;
    for (std::size_t y = 0; y < 100; ++y) {
        const std::uint32_t from = y ? wrong->row_end[y - 1] : 0;
        std::copy(want.begin() + from, want.begin() + wrong->row_end[y],
                  wrong->features.begin() + from);
    }
    EXPECT_TRUE(same(want, checked(img, wrong, &rows)));
    // An expected image of another size is ignored.
    EXPECT_TRUE(
        same(want, checked(img, expect(SceneGenerator(scene(160, 120)).render(2).left), &rows)));
    EXPECT_EQ(0u, rows);
}

TEST(FrameWork, StopsWithWorkInFlight) {
    auto inner = make_scene_source(scene(640, 480), 2);
    for (int i = 0; i < 3; ++i) {
        FrameWork work(*inner, kNoMaps, ExtractorParams{}, true, 2, 6);
        work.source().frame(0, 0);
    }  // destroyed while frames are read and extracted ahead
}

}  // namespace
}  // namespace binofeat
