#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "capture.hpp"
#include "io/frame_source.hpp"
#include "io/io.hpp"

namespace binofeat {
namespace {

std::string data(const std::string& name) {
    return std::string(BINOFEAT_DATA) + "/" + name;
}

// Expects f() to throw a one-line InputError that mentions `what`.
void expect_input_error(const std::function<void()>& f, const std::string& what) {
    try {
        f();
        ADD_FAILURE() << "no InputError; expected one mentioning " << what;
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(what), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
}

// All frames of a video, decoded here with OpenCV and converted to grey.
std::vector<ImageU8> decode_all(const std::string& path, int limit = 1 << 30) {
    cv::VideoCapture cap(path);
    std::vector<ImageU8> out;
    cv::Mat m, g;
    while (static_cast<int>(out.size()) < limit && cap.read(m)) {
        cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
        ImageU8 img(g.cols, g.rows);
        for (int y = 0; y < g.rows; ++y) std::memcpy(img.row(y), g.ptr<std::uint8_t>(y), g.cols);
        out.push_back(std::move(img));
    }
    return out;
}

// A small grey MJPEG video of `frames` distinct 64x48 frames in the test's temporary directory.
class TinyVideo {
  public:
    TinyVideo(const std::string& name, int frames, int seed)
        : path_(testing::TempDir() + "binofeat_" + std::to_string(getpid()) + "_" + name) {
        cv::VideoWriter w(path_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(64, 48),
                          false);
        if (!w.isOpened()) throw std::runtime_error("cannot write " + path_);
        for (int k = 0; k < frames; ++k) {
            cv::Mat f(48, 64, CV_8U);
            for (int y = 0; y < 48; ++y)
                for (int x = 0; x < 64; ++x)
                    f.at<std::uint8_t>(y, x) =
                        static_cast<std::uint8_t>((x * 3 + y * (k + seed)) & 255);
            cv::rectangle(f, cv::Rect(4 * k % 56, 8, 8, 8), cv::Scalar(255), cv::FILLED);
            w.write(f);
        }
    }
    ~TinyVideo() { std::remove(path_.c_str()); }
    const std::string& path() const { return path_; }

  private:
    std::string path_;
};

TEST(SceneSource, SizesAndDescription) {
    SceneParams p;
    p.width = 320;
    p.height = 240;
    p.seed = 7;
    auto s = make_scene_source(p, 2);
    EXPECT_EQ(s->width(), 320);
    EXPECT_EQ(s->height(), 240);
    EXPECT_EQ(s->cameras(), 2);
    EXPECT_EQ(s->describe(), "scene 320x240 seed 7");
    for (int c : {0, 1}) {
        const ImageU8& f = s->frame(c, 0);
        EXPECT_EQ(f.width, 320);
        EXPECT_EQ(f.height, 240);
        EXPECT_EQ(f.data.size(), 320u * 240u);
    }
    EXPECT_THROW(s->frame(2, 0), std::out_of_range);
    EXPECT_THROW(s->frame(0, -1), std::out_of_range);
    auto mono = make_scene_source(p, 1);
    EXPECT_EQ(mono->cameras(), 1);
    EXPECT_THROW(mono->frame(1, 0), std::out_of_range);
    EXPECT_THROW(make_scene_source(p, 3), std::invalid_argument);
    p.width = 10;
    EXPECT_THROW(make_scene_source(p, 2), std::invalid_argument);
}

TEST(SceneSource, DeterministicAndEqualToTheGenerator) {
    SceneParams p;
    p.width = 320;
    p.height = 240;
    auto a = make_scene_source(p, 2);
    auto b = make_scene_source(p, 2);
    auto mono = make_scene_source(p, 1);
    SceneParams q = p;
    q.frames = SceneGenerator::max_frames(p);
    const SceneGenerator gen(q);
    for (int n : {0, 5, 12}) {  // 12: past p.frames, which does not bound the source
        const SceneFrame f = gen.render(n, false);
        EXPECT_EQ(a->frame(0, n).data, f.left.data) << n;
        EXPECT_EQ(a->frame(1, n).data, f.right.data) << n;
        EXPECT_EQ(b->frame(1, n).data, f.right.data) << n;
        EXPECT_EQ(mono->frame(0, n).data, f.left.data) << n;
    }
    EXPECT_NE(a->frame(0, 0).data, a->frame(0, 1).data);
}

TEST(SceneSource, LoopsWhereTheMotionEnds) {
    SceneParams p;
    p.width = 320;
    p.height = 240;
    const int length = SceneGenerator::max_frames(p);  // motion_z runs into the nearest plane
    ASSERT_GT(length, p.frames);
    auto s = make_scene_source(p, 2);
    const std::vector<std::uint8_t> first = s->frame(0, 0).data;
    const std::vector<std::uint8_t> second = s->frame(1, 1).data;
    EXPECT_EQ(s->frame(0, length).data, first);
    EXPECT_EQ(s->frame(1, 2 * length + 1).data, second);
    EXPECT_NE(s->frame(0, length - 1).data, first);
    EXPECT_EQ(s->frame_key(length + 3), 3);
    EXPECT_EQ(s->next_visit(3), length + 3);

    p.motion_z = 0;  // nothing to run into: a million frames
    auto far = make_scene_source(p, 1);
    SceneParams q = p;
    q.frames = 5001;
    EXPECT_EQ(far->frame(0, 5000).data, SceneGenerator(q).render(5000, false).left.data);
}

TEST(SceneSource, KeepsRecentFrames) {
    SceneParams p;
    p.width = 160;
    p.height = 120;
    auto s = make_scene_source(p, 2);
    const ImageU8& left = s->frame(0, 0);
    const ImageU8& right = s->frame(1, 0);
    const std::vector<std::uint8_t> copy = left.data;
    for (int n = 1; n <= 3; ++n) {
        (void)s->frame(0, n);
        (void)s->frame(1, n);
    }
    EXPECT_EQ(left.data, copy);  // still valid after three other frames
    EXPECT_EQ(&s->frame(0, 0), &left);
    EXPECT_EQ(&s->frame(1, 0), &right);
}

TEST(FileSource, StereoPairsLoop) {
    const std::vector<std::string> left = {data("left01.jpg"), data("left02.jpg"),
                                           data("left03.jpg")};
    const std::vector<std::string> right = {data("right01.jpg"), data("right02.jpg"),
                                            data("right03.jpg")};
    auto s = make_file_source(left, right);
    EXPECT_EQ(s->width(), 640);
    EXPECT_EQ(s->height(), 480);
    EXPECT_EQ(s->cameras(), 2);
    EXPECT_EQ(s->describe(), "files left01.jpg.. right01.jpg.. (3 pairs)");
    EXPECT_EQ(s->frame(0, 0).data, load_grey(left[0]).data);
    EXPECT_EQ(s->frame(1, 2).data, load_grey(right[2]).data);
    EXPECT_EQ(&s->frame(0, 3), &s->frame(0, 0));
    EXPECT_EQ(&s->frame(1, 7), &s->frame(1, 1));
    EXPECT_NE(s->frame(0, 0).data, s->frame(0, 1).data);
    EXPECT_THROW(s->frame(2, 0), std::out_of_range);
}

// Frames listed more than once share a key (FrameSource::frame_key), and only those: a pair is
// the same pair only if both its files are.
TEST(FileSource, RepeatedPairsShareAKey) {
    const std::string l1 = data("left01.jpg"), l2 = data("left02.jpg");
    const std::string r1 = data("right01.jpg"), r2 = data("right02.jpg");
    auto s = make_file_source({l1, l2, l1, l1}, {r1, r2, r1, r2});
    EXPECT_EQ(0, s->frame_key(0));
    EXPECT_EQ(1, s->frame_key(1));
    EXPECT_EQ(0, s->frame_key(2));  // the same two files as pair 0
    EXPECT_EQ(3, s->frame_key(3));  // left01 with right02: a pair of its own
    EXPECT_EQ(1, s->frame_key(5));  // the sequence loops
    EXPECT_EQ(s->frame(0, 2).data, s->frame(0, 0).data);
    EXPECT_EQ(s->frame(1, 2).data, s->frame(1, 0).data);
    auto mono = make_file_source({l1, l2, l1}, {});
    EXPECT_EQ(0, mono->frame_key(2));
    // The next visit of a pair's files, within the list.
    EXPECT_EQ(2, s->next_visit(0));
    EXPECT_EQ(-1, s->next_visit(1));
    EXPECT_EQ(-1, s->next_visit(2));
    EXPECT_EQ(-1, s->next_visit(3));
    EXPECT_EQ(-1, s->next_visit(4));  // past the list
    EXPECT_EQ(2, mono->next_visit(0));
}

TEST(FileSource, Monocular) {
    auto s = make_file_source({data("left01.jpg")}, {});
    EXPECT_EQ(s->cameras(), 1);
    EXPECT_EQ(s->describe(), "files left01.jpg (1)");
    EXPECT_EQ(&s->frame(0, 5), &s->frame(0, 0));
    EXPECT_THROW(s->frame(1, 0), std::out_of_range);
    auto many = make_file_source({data("left01.jpg"), data("left02.jpg")}, {});
    EXPECT_EQ(many->describe(), "files left01.jpg.. (2)");
}

TEST(FileSource, Errors) {
    expect_input_error(
        [] {
            make_file_source({data("left01.jpg"), data("aloeL.jpg")}, {});
        },
        "aloeL.jpg");
    expect_input_error([] { make_file_source({data("left01.jpg")}, {data("aloeR.jpg")}); },
                       "aloeR.jpg");
    expect_input_error(
        [] {
            make_file_source({data("left01.jpg"), data("no_such.png")}, {});
        },
        "no_such.png");
    expect_input_error(
        [] {
            make_file_source({data("left01.jpg"), data("left02.jpg")}, {data("right01.jpg")});
        },
        "2 left images but 1 right");
    expect_input_error([] { make_file_source({}, {}); }, "no input images");
}

TEST(VideoSource, Vtest) {
    const std::string path = data("vtest.avi");
    auto s = make_video_source(path, "");
    EXPECT_EQ(s->width(), 768);
    EXPECT_EQ(s->height(), 576);
    EXPECT_EQ(s->cameras(), 1);
    EXPECT_EQ(s->describe(), "video vtest.avi");
    const std::vector<ImageU8> ref = decode_all(path, 101);
    ASSERT_EQ(ref.size(), 101u);  // the video has frames
    for (int n : {0, 1, 100, 3}) {
        const ImageU8& f = s->frame(0, n);
        EXPECT_EQ(f.width, 768);
        EXPECT_EQ(f.height, 576);
        EXPECT_EQ(f.data, ref[n].data) << n;  // grey, as OpenCV converts it
    }
    EXPECT_NE(s->frame(0, 0).data, s->frame(0, 50).data);
    EXPECT_THROW(s->frame(1, 0), std::out_of_range);

    auto stereo = make_video_source(path, path);
    EXPECT_EQ(stereo->cameras(), 2);
    EXPECT_EQ(stereo->describe(), "video vtest.avi vtest.avi");
    EXPECT_EQ(stereo->frame(1, 7).data, ref[7].data);
    EXPECT_EQ(stereo->frame(0, 7).data, ref[7].data);
}

TEST(VideoSource, LoopsAndRereadsDroppedFrames) {
    const TinyVideo video("loop.avi", 20, 1);
    const std::vector<ImageU8> ref = decode_all(video.path());
    ASSERT_EQ(ref.size(), 20u);
    // No cache to speak of: eight frames are kept, the others are decoded again when needed.
    auto s = make_video_source(video.path(), "", 0);
    for (int n = 0; n < 20; ++n) EXPECT_EQ(s->frame(0, n).data, ref[n].data) << n;
    for (int n : {20, 35, 3, 39, 19, 40, 0}) EXPECT_EQ(s->frame(0, n).data, ref[n % 20].data) << n;
    // A generous cache decodes each frame once; the answers are the same.
    auto cached = make_video_source(video.path(), "");
    for (int n : {45, 2, 19, 20}) EXPECT_EQ(cached->frame(0, n).data, ref[n % 20].data) << n;
}

TEST(VideoSource, StereoLengthIsTheShorterVideo) {
    const TinyVideo longer("long.avi", 20, 1), shorter("short.avi", 12, 5);
    const std::vector<ImageU8> a = decode_all(longer.path()), b = decode_all(shorter.path());
    ASSERT_EQ(a.size(), 20u);
    ASSERT_EQ(b.size(), 12u);
    auto s = make_video_source(longer.path(), shorter.path(), 0);
    EXPECT_EQ(s->frame(0, 15).data, a[3].data);  // the end of the shorter one is found first
    EXPECT_EQ(s->frame(1, 15).data, b[3].data);
    EXPECT_EQ(s->frame(0, 11).data, a[11].data);
    EXPECT_EQ(s->frame(1, 24).data, b[0].data);
    EXPECT_EQ(s->frame(0, 24).data, a[0].data);
}

// Only videos: an image, an empty file, a directory or a file no backend opens is one line naming
// the file, and neither OpenCV nor FFmpeg (nor GStreamer, which is not tried) prints anything.
TEST(VideoSource, OpensVideosOnly) {
    const std::string dir = testing::TempDir() + "binofeat_" + std::to_string(getpid()) + "_";
    const cv::Mat img(48, 64, CV_8U, cv::Scalar(90));
    struct Case {
        std::string file, expect;
    };
    std::vector<Case> cases;
    for (const char* ext : {"png", "jpg", "bmp", "tiff", "pgm"}) {
        const std::string path = dir + "still." + ext;
        ASSERT_TRUE(cv::imwrite(path, img)) << path;
        std::string kind = ext == std::string("jpg")   ? "JPEG"
                           : ext == std::string("pgm") ? "PNM"
                                                       : ext;
        for (char& c : kind) c = static_cast<char>(std::toupper(c));
        cases.push_back({path, "video '" + path + "' is a " + kind + " image, not a video"});
    }
    const std::string empty = dir + "empty.avi", text = dir + "text.avi";
    std::fclose(std::fopen(empty.c_str(), "w"));
    if (std::FILE* f = std::fopen(text.c_str(), "w")) {
        std::fputs("not a video at all\n", f);
        std::fclose(f);
    }
    cases.push_back({empty, "video '" + empty + "' is empty"});
    cases.push_back({text, "cannot open video '" + text + "'"});
    cases.push_back({testing::TempDir(), "a directory"});
    for (const Case& c : cases) {
        const std::string err = test::stderr_of([&] {
            expect_input_error([&] { make_video_source(c.file, ""); }, c.expect);
            expect_input_error([&] { make_video_source(data("vtest.avi"), c.file); }, c.expect);
        });
        EXPECT_EQ(err, "") << c.file;
        if (c.file != testing::TempDir()) std::remove(c.file.c_str());
    }
    // A cut video still opens (its frames up to the cut), and FFmpeg's complaints about the
    // broken last frame stay off stderr.
    const std::string cut = dir + "cut.avi";
    {
        std::ifstream in(data("vtest.avi"), std::ios::binary);
        std::vector<char> head(400000);
        in.read(head.data(), static_cast<std::streamsize>(head.size()));
        std::ofstream(cut, std::ios::binary).write(head.data(), in.gcount());
    }
    int frames = 0;
    std::vector<std::string> cut_short;
    const std::string err = test::stderr_of([&] {
        auto s = make_video_source(cut, "");
        EXPECT_TRUE(s->cut_short().empty()) << "before its end is read";
        while (s->has_frame(frames)) (void)s->frame(0, frames++);
        cut_short = s->cut_short();
    });
    EXPECT_EQ(err, "");
    EXPECT_GT(frames, 10);
    EXPECT_LT(frames, 795);
    // ... and says that it ended before its header said.
    ASSERT_EQ(1u, cut_short.size());
    EXPECT_EQ("video '" + cut + "' ends after " + std::to_string(frames) + " of the 795 frames " +
                  "its header declares",
              cut_short[0]);
    // A whole video, read to its end, is not cut short.
    auto whole = make_video_source(data("vtest.avi"), "");
    for (int n = 0; whole->has_frame(n); ++n) {
    }
    EXPECT_TRUE(whole->cut_short().empty());
    std::remove(cut.c_str());
}

TEST(VideoSource, Errors) {
    expect_input_error([] { make_video_source(data("no_such.avi"), ""); }, "no_such.avi");
    expect_input_error([] { make_video_source(data("vtest.avi"), data("Megamind.avi")); },
                       "Megamind.avi");
    expect_input_error([] { make_video_source(data("vtest.avi"), data("no_such.avi")); },
                       "no_such.avi");
}

}  // namespace
}  // namespace binofeat
