// Tests of the rectification kernel (rectify.hpp) and the calibration loader (calibration.hpp)
// against synthetic maps, OpenCV's remap and the shipped calibration of opencv-doc's stereo pairs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "algorithm/rectify.hpp"
#include "io/calibration.hpp"
#include "io/file_storage.hpp"
#include "io/io.hpp"

namespace binofeat {
namespace {

const std::string kDataDir = "/usr/share/doc/opencv-doc/examples/data";

std::string source_dir() {
#ifdef BINOFEAT_SOURCE_DIR
    return BINOFEAT_SOURCE_DIR;
#else
    const std::string file = __FILE__;
    const std::string suffix = "tests/test_rectify.cpp";
    if (file.size() >= suffix.size() &&
        file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0) {
        const std::string dir = file.substr(0, file.size() - suffix.size());
        return dir.empty() ? "." : dir;
    }
    return ".";
#endif
}

std::string shipped_calibration() {
    return source_dir() + "/configs/opencv_stereo_calib.yml";
}

ImageU8 pseudo_random_image(int w, int h) {
    ImageU8 img(w, h);
    std::uint32_t s = 12345;
    for (auto& p : img.data) {
        s = s * 1664525u + 1013904223u;
        p = static_cast<std::uint8_t>(s >> 24);
    }
    return img;
}

ImageU8 to_image(const cv::Mat& gray) {
    ImageU8 img(gray.cols, gray.rows);
    for (int y = 0; y < gray.rows; ++y) std::copy(gray.ptr(y), gray.ptr(y) + gray.cols, img.row(y));
    return img;
}

cv::Mat to_mat(const ImageU8& img) {
    cv::Mat m(img.height, img.width, CV_8UC1);
    for (int y = 0; y < img.height; ++y) std::copy(img.row(y), img.row(y) + img.width, m.ptr(y));
    return m;
}

cv::Mat load_gray(const std::string& name) {
    return cv::imread(kDataDir + "/" + name, cv::IMREAD_GRAYSCALE);
}

#define REQUIRE_IMAGE(m, name)                                                              \
    do {                                                                                    \
        if ((m).empty()) {                                                                  \
            GTEST_SKIP() << "opencv-doc image " << kDataDir << "/" << (name) << " missing"; \
        }                                                                                   \
    } while (0)

// Float maps of the left camera of the shipped calibration, computed as load_stereo_maps does.
void left_float_maps(cv::Size size, cv::Mat& map_x, cv::Mat& map_y) {
    cv::FileStorage fs(shipped_calibration(), cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened()) << shipped_calibration();
    cv::Mat M1, D1, M2, D2, R, T, R1, R2, P1, P2, Q;
    fs["M1"] >> M1;
    fs["D1"] >> D1;
    fs["M2"] >> M2;
    fs["D2"] >> D2;
    fs["R"] >> R;
    fs["T"] >> T;
    cv::stereoRectify(M1, D1, M2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0,
                      size);
    cv::initUndistortRectifyMap(M1, D1, R1, P1, size, CV_32FC1, map_x, map_y);
}

double mean_vertical_offset(const cv::Mat& left, const cv::Mat& right) {
    std::vector<cv::Point2f> cl, cr;
    const cv::Size board(9, 6);
    if (!cv::findChessboardCorners(left, board, cl) || !cv::findChessboardCorners(right, board, cr))
        return -1.0;
    const cv::TermCriteria crit(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
    cv::cornerSubPix(left, cl, cv::Size(11, 11), cv::Size(-1, -1), crit);
    cv::cornerSubPix(right, cr, cv::Size(11, 11), cv::Size(-1, -1), crit);
    if ((cl.back() - cl.front()).dot(cr.back() - cr.front()) < 0)
        std::reverse(cr.begin(), cr.end());
    double sum = 0;
    for (std::size_t i = 0; i < cl.size(); ++i) sum += std::fabs(cl[i].y - cr[i].y);
    return sum / static_cast<double>(cl.size());
}

TEST(Rectify, IdentityIsExact) {
    for (int f : {0, 4, 12}) {
        const ImageU8 src = pseudo_random_image(37, 23);
        const RectifyMap map = RectifyMap::identity(src.width, src.height, f);
        EXPECT_TRUE(map.is_identity());
        EXPECT_EQ(remap(src, map).data, src.data) << "frac_bits " << f;
        EXPECT_EQ(map.source_rows(5), std::make_pair(5, 5));
        EXPECT_EQ(map.max_row_span(), 1);
        EXPECT_EQ(map.max_lookahead(), 0);
    }
    const cv::Mat real = load_gray("left01.jpg");
    REQUIRE_IMAGE(real, "left01.jpg");
    const ImageU8 src = to_image(real);
    EXPECT_EQ(remap(src, RectifyMap::identity(src.width, src.height)).data, src.data);
}

TEST(Rectify, WholePixelShiftLetsZerosIn) {
    const ImageU8 src = pseudo_random_image(20, 10);
    RectifyMap map = RectifyMap::identity(src.width, src.height);
    for (auto& v : map.src_x) v -= 16;  // out(x, y) = src(x - 1, y)
    for (auto& v : map.src_y) v += 16;  // ... and src(x - 1, y + 1)
    EXPECT_FALSE(map.is_identity());
    const ImageU8 out = remap(src, map);
    for (int y = 0; y < src.height; ++y) {
        for (int x = 0; x < src.width; ++x) {
            const bool inside = x >= 1 && y + 1 < src.height;
            EXPECT_EQ(out.at(x, y), inside ? src.at(x - 1, y + 1) : 0) << x << "," << y;
        }
    }
    EXPECT_EQ(map.source_rows(0), std::make_pair(1, 1));
    EXPECT_EQ(map.source_rows(src.height - 1), std::make_pair(0, -1));
    EXPECT_EQ(map.max_lookahead(), 1);
}

TEST(Rectify, HalfPixelIsRoundedMean) {
    ImageU8 src(4, 3);
    const std::uint8_t values[] = {0, 1, 255, 254, 10, 13, 100, 3, 7, 8, 200, 201};
    std::copy(std::begin(values), std::end(values), src.data.begin());
    // Half a pixel right: mean of horizontal neighbours, rounded half up.
    RectifyMap h = RectifyMap::identity(4, 3);
    for (auto& v : h.src_x) v += 8;
    const ImageU8 oh = remap(src, h);
    // Half a pixel right and down: mean of four neighbours, rounded half up.
    RectifyMap d = h;
    for (auto& v : d.src_y) v += 8;
    const ImageU8 od = remap(src, d);
    for (int y = 0; y < 3; ++y) {
        for (int x = 0; x < 4; ++x) {
            if (x == 3) {  // between the last column and the column beyond: outside
                EXPECT_EQ(oh.at(x, y), 0);
                continue;
            }
            EXPECT_EQ(oh.at(x, y), (src.at(x, y) + src.at(x + 1, y) + 1) / 2) << x << "," << y;
            if (y == 2) {
                EXPECT_EQ(od.at(x, y), 0);
                continue;
            }
            const int sum =
                src.at(x, y) + src.at(x + 1, y) + src.at(x, y + 1) + src.at(x + 1, y + 1);
            EXPECT_EQ(od.at(x, y), (sum + 2) / 4) << x << "," << y;
        }
    }
    EXPECT_EQ(d.source_rows(0), std::make_pair(0, 1));
    EXPECT_EQ(d.max_row_span(), 2);
}

TEST(Rectify, AgreesWithOpenCvRemapOnRealImage) {
    const cv::Mat img = load_gray("left01.jpg");
    REQUIRE_IMAGE(img, "left01.jpg");
    cv::Mat map_x, map_y;
    ASSERT_NO_FATAL_FAILURE(left_float_maps(img.size(), map_x, map_y));
    cv::Mat expected;
    cv::remap(img, expected, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
    const ImageU8 src = to_image(img);
    struct Agreement {
        double within_one, exact;
    };
    // Compares remap_row with cv::remap of (map_x, map_y) on the quantised LUT `map`.
    auto compare = [&](const RectifyMap& map, const cv::Mat& mx, const cv::Mat& my) {
        cv::Mat expected;
        cv::remap(img, expected, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
        std::vector<std::uint8_t> row(img.cols);
        long within = 0, exact = 0;
        for (int y = 0; y < img.rows; ++y) {
            remap_row(src, map, y, row.data());
            for (int x = 0; x < img.cols; ++x) {
                const int diff = std::abs(int{row[x]} - int{expected.at<std::uint8_t>(y, x)});
                within += diff <= 1;
                exact += diff == 0;
            }
        }
        const double n = static_cast<double>(img.total());
        return Agreement{within / n, exact / n};
    };
    auto quantised = [&](int f) {
        return RectifyMap::from_float(img.cols, img.rows, map_x.ptr<float>(), map_y.ptr<float>(),
                                      f);
    };

    // frac_bits 5 is OpenCV's own LUT precision (INTER_BITS): only pixels whose neighbourhood
    // crosses the border (OpenCV blends in the border value, the kernel outputs 0) may differ.
    const Agreement a5 = compare(quantised(5), map_x, map_y);
    std::printf("frac_bits 5 vs float maps: %.4f%% within 1, %.4f%% exact\n", 100 * a5.within_one,
                100 * a5.exact);
    EXPECT_GE(a5.within_one, 0.99);
    EXPECT_GE(a5.exact, 0.999);

    // frac_bits 4 (the default): the arithmetic is exact when OpenCV samples the same
    // coordinates; against the float maps the coarser LUT (1/16 px, OpenCV rounds to 1/32 px)
    // moves strong edges by more than one grey level at a few percent of the pixels.
    const RectifyMap m4 = quantised(4);
    cv::Mat qx(img.size(), CV_32FC1), qy(img.size(), CV_32FC1);
    for (std::size_t i = 0; i < img.total(); ++i) {
        const bool in = m4.inside(i);
        qx.ptr<float>()[i] = in ? m4.src_x[i] / 16.0f : -10.0f;
        qy.ptr<float>()[i] = in ? m4.src_y[i] / 16.0f : -10.0f;
    }
    const Agreement q4 = compare(m4, qx, qy);
    const Agreement a4 = compare(m4, map_x, map_y);
    std::printf(
        "frac_bits 4 vs its own coordinates: %.4f%% exact; vs float maps: %.4f%% within "
        "1, %.4f%% exact\n",
        100 * q4.exact, 100 * a4.within_one, 100 * a4.exact);
    EXPECT_GE(q4.exact, 0.999);
    EXPECT_GE(a4.within_one, 0.95);

    // load_stereo_maps produces the same left LUT.
    const StereoMaps maps = load_stereo_maps(shipped_calibration(), img.cols, img.rows);
    const RectifyMap ref =
        RectifyMap::from_float(img.cols, img.rows, map_x.ptr<float>(), map_y.ptr<float>());
    EXPECT_EQ(maps.left.src_x, ref.src_x);
    EXPECT_EQ(maps.left.src_y, ref.src_y);
    EXPECT_GT(maps.left.max_row_span(), 1);
}

TEST(Calibration, MissingFileThrowsWithPath) {
    const std::string path = "/nonexistent/binofeat/no_such_calib.yml";
    try {
        load_stereo_maps(path, 640, 480);
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
}

TEST(Calibration, BadContentsThrow) {
    const cv::Mat I = cv::Mat::eye(3, 3, CV_64F), D = cv::Mat::zeros(1, 5, CV_64F);
    const cv::Mat T = (cv::Mat_<double>(3, 1) << -1, 0, 0);
    const std::string path = ::testing::TempDir() + "binofeat_bad_calib.yml";
    auto message = [&](int w, int h) {
        try {
            load_stereo_maps(path, w, h);
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string("no exception");
    };
    save_stereo_calibration(path, I, D, I, D, I, cv::Mat::eye(2, 3, CV_64F), 64, 48);
    EXPECT_NE(message(64, 48).find("T is 2x3"), std::string::npos) << message(64, 48);
    save_stereo_calibration(path, I, D, I, D, I, T, 64, 48);
    EXPECT_NE(message(32, 24).find("calibrated for 64x48"), std::string::npos) << message(32, 24);
    {
        cv::FileStorage fs(path, cv::FileStorage::WRITE);
        fs << "M1" << I << "D1" << D << "M2" << I << "D2" << D << "T" << T;
    }
    EXPECT_NE(message(64, 48).find("missing matrix R"), std::string::npos) << message(64, 48);
    EXPECT_NE(message(64, 48).find(path), std::string::npos);
    std::remove(path.c_str());
}

TEST(Calibration, SaveLoadRoundTrip) {
    cv::FileStorage fs(shipped_calibration(), cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened()) << shipped_calibration();
    cv::Mat M1, D1, M2, D2, R, T;
    fs["M1"] >> M1;
    fs["D1"] >> D1;
    fs["M2"] >> M2;
    fs["D2"] >> D2;
    fs["R"] >> R;
    fs["T"] >> T;
    const std::string path = ::testing::TempDir() + "binofeat_roundtrip.xml";
    save_stereo_calibration(path, M1, D1, M2, D2, R, T, 640, 480);
    const StereoMaps a = load_stereo_maps(shipped_calibration(), 640, 480);
    const StereoMaps b = load_stereo_maps(path, 640, 480);
    EXPECT_EQ(a.left.src_x, b.left.src_x);
    EXPECT_EQ(a.right.src_y, b.right.src_y);
    std::remove(path.c_str());
}

// The shipped calibration's matrices, for tests that change one field.
struct Calib {
    cv::Mat M1, D1, M2, D2, R, T;
};

Calib shipped_matrices() {
    cv::FileStorage fs(shipped_calibration(), cv::FileStorage::READ);
    Calib c;
    fs["M1"] >> c.M1;
    fs["D1"] >> c.D1;
    fs["M2"] >> c.M2;
    fs["D2"] >> c.D2;
    fs["R"] >> c.R;
    fs["T"] >> c.T;
    return c;
}

// The one-line message load_stereo_maps gives for `c` at 640x480 ("" if it loads).
std::string problem_with(const Calib& c) {
    const std::string path = ::testing::TempDir() + "binofeat_check_calib.yml";
    save_stereo_calibration(path, c.M1, c.D1, c.M2, c.D2, c.R, c.T, 640, 480);
    std::string message;
    try {
        load_stereo_maps(path, 640, 480);
    } catch (const InputError& e) {
        message = e.what();
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        EXPECT_EQ(message.rfind("calibration '" + path + "': ", 0), 0u) << message;
        message = message.substr(message.find("': ") + 3);
    }
    std::remove(path.c_str());
    return message;
}

TEST(Calibration, ShippedCalibrationPassesTheChecks) {
    EXPECT_EQ(problem_with(shipped_matrices()), "");
    const StereoMaps maps = load_stereo_maps(shipped_calibration(), 640, 480);
    std::printf("shipped calibration in view: left %.4f%%, right %.4f%%\n",
                100 * in_view_share(maps.left), 100 * in_view_share(maps.right));
    EXPECT_GT(in_view_share(maps.left), 0.99);
    EXPECT_GT(in_view_share(maps.right), 0.99);
    EXPECT_EQ(in_view_share(RectifyMap::identity(64, 48)), 1.0);
    // The same from the file's text.
    std::ifstream in(shipped_calibration());
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    const StereoMaps again = stereo_maps_from_text(text, "shipped", 640, 480);
    EXPECT_EQ(again.left.src_x, maps.left.src_x);
    EXPECT_EQ(again.right.src_y, maps.right.src_y);
}

TEST(Calibration, ImplausibleValuesAreErrorsNamingTheField) {
    const Calib good = shipped_matrices();
    auto with = [&](const std::function<void(Calib&)>& change) {
        Calib c{good.M1.clone(), good.D1.clone(), good.M2.clone(),
                good.D2.clone(), good.R.clone(),  good.T.clone()};
        change(c);
        return problem_with(c);
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(with([&](Calib& c) { c.M1.at<double>(0, 2) = nan; }),
              "M1 holds NaN (row 0, column 2)");
    EXPECT_EQ(with([](Calib& c) { c.D2.at<double>(1) = HUGE_VAL; }),
              "D2 holds inf (row 0, column 1)");
    EXPECT_EQ(with([](Calib& c) { c.M1 = cv::Mat::zeros(3, 3, CV_64F); }), "M1 is singular");
    EXPECT_EQ(with([](Calib& c) { c.M2.row(1) = c.M2.row(0) * 2; }), "M2 is singular");
    EXPECT_EQ(with([](Calib& c) { c.M1.at<double>(1, 1) *= -1; }).find("M1 has focal lengths"), 0u);
    EXPECT_EQ(with([](Calib& c) { c.M2.at<double>(2, 2) = 2; }),
              "M2 is not a camera matrix [fx s cx; 0 fy cy; 0 0 1]");
    EXPECT_EQ(with([](Calib& c) { c.M1.at<double>(0, 2) = 900; }),
              "M1 has its principal point at (900, 235.032), outside the 640x480 image");
    EXPECT_EQ(with([](Calib& c) { c.D1.at<double>(4) = 1e5; }),
              "D1 coefficient 4 is 100000, beyond +-1000");
    EXPECT_EQ(with([](Calib& c) { c.T.at<double>(0) = 1e300; }),
              "T has length 1e+300, beyond 1e+06 (in the calibration's units)");
    EXPECT_EQ(with([](Calib& c) { c.T = cv::Mat::zeros(3, 1, CV_64F); }),
              "T has length 0; the cameras must be apart");
    EXPECT_EQ(with([](Calib& c) { c.R.at<double>(0, 1) = 0.5; }).find("R is not a rotation (R^T R"),
              0u);
    EXPECT_EQ(with([](Calib& c) { c.R = -cv::Mat::eye(3, 3, CV_64F); }),
              "R is not a rotation (determinant -1)");
    // A rotation of 60 degrees about the vertical axis: every field is plausible, but the left
    // camera's rectified view leaves its image.
    const std::string away = with(
        [](Calib& c) { cv::Rodrigues(cv::Mat((cv::Mat_<double>(3, 1) << 0, CV_PI / 3, 0)), c.R); });
    EXPECT_EQ(away.find("the left camera's rectified image (M1, D1, R, T) shows its source at "
                        "only "),
              0u)
        << away;
    EXPECT_NE(away.find("less than 50%"), std::string::npos) << away;
}

TEST(Calibration, BadFileFieldsAreErrors) {
    const std::string path = ::testing::TempDir() + "binofeat_fields_calib.yml";
    auto message = [&](const std::string& text) {
        std::ofstream(path) << text;
        try {
            load_stereo_maps(path, 640, 480);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no exception");
    };
    std::ifstream in(shipped_calibration());
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    auto replaced = [&](const std::string& from, const std::string& to) {
        std::string t = text;
        t.replace(t.find(from), from.size(), to);
        return t;
    };
    EXPECT_NE(
        message(replaced("image_width: 640", "image_width: -640")).find("image_width is -640"),
        std::string::npos);
    // A matrix declared huge is refused before OpenCV allocates it.
    EXPECT_NE(message(replaced("rows: 3\n   cols: 3", "rows: 100000\n   cols: 100000"))
                  .find("M1 is 100000x100000, far from any calibration matrix"),
              std::string::npos);
    // Found by fuzz_calibration: a size that is not a number made OpenCV allocate 16 GB.
    EXPECT_NE(message(replaced("cols: 3", "cols: \xff 3"))
                  .find("M1 is not a matrix (rows and cols must be integers)"),
              std::string::npos);
    EXPECT_NE(message(replaced("M1: !!opencv-matrix", "M1: [ 1, 2, 3 ]\nX1: !!opencv-matrix"))
                  .find("M1 is not a matrix"),
              std::string::npos);
    // Found by fuzz_calibration: OpenCV's parser let a std::length_error out.
    std::ifstream crash(source_dir() +
                        "/tests/fuzz/regressions/calibration/"
                        "crash_length_error_in_parser.yml");
    EXPECT_NE(message(std::string((std::istreambuf_iterator<char>(crash)), {}))
                  .find("cannot parse file (basic_string::_M_create)"),
              std::string::npos);
    // Found by fuzz_calibration: 17 bytes on which OpenCV's YAML parser never returns (an
    // indented top level); a "..." before a '-' does the same. Both refused before OpenCV
    // parses (io/file_storage.hpp).
    std::ifstream hang(source_dir() +
                       "/tests/fuzz/regressions/calibration/"
                       "timeout_yaml_parser_never_returns.yml");
    EXPECT_NE(message(std::string((std::istreambuf_iterator<char>(hang)), {}))
                  .find("cannot parse file (line 2: the top level must start in column 0)"),
              std::string::npos);
    EXPECT_NE(message("%YAML:1.0\na: 1\n...\n-x\n").find("line 3: '...' ends a YAML document"),
              std::string::npos);
    // Found by fuzz_calibration: NUL bytes in an XML header crashed OpenCV's XML parser.
    std::ifstream nul(source_dir() +
                      "/tests/fuzz/regressions/calibration/crash_nul_bytes_in_xml_header.xml");
    EXPECT_NE(message(std::string((std::istreambuf_iterator<char>(nul)), {}))
                  .find("cannot parse file (byte 14 is NUL: not a text file (YAML, XML, JSON))"),
              std::string::npos);
    // Found by fuzz_calibration: a file holding a bare value, not a map.
    EXPECT_NE(message("%YAML:1.0\n-%").find("holds no named matrices"), std::string::npos);
    EXPECT_NE(message("%YAML:1.0\nM1: [").find("cannot parse file"), std::string::npos);
    EXPECT_NE(message("").find("cannot parse file"), std::string::npos);
    try {
        stereo_maps_from_text("nonsense", "mem.yml", 640, 480);
        ADD_FAILURE() << "no exception";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("calibration 'mem.yml': cannot parse file", 0), 0u)
            << e.what();
    }
    std::remove(path.c_str());
}

TEST(Calibration, ShippedCalibrationAlignsRows) {
    const cv::Mat left = load_gray("left01.jpg");
    const cv::Mat right = load_gray("right01.jpg");
    REQUIRE_IMAGE(left, "left01.jpg");
    REQUIRE_IMAGE(right, "right01.jpg");
    const StereoMaps maps = load_stereo_maps(shipped_calibration(), left.cols, left.rows);
    const double before = mean_vertical_offset(left, right);
    const double after = mean_vertical_offset(to_mat(remap(to_image(left), maps.left)),
                                              to_mat(remap(to_image(right), maps.right)));
    std::printf("left01/right01 mean |yL - yR|: before %.3f px, after %.3f px\n", before, after);
    ASSERT_GE(before, 0.0) << "chessboard not found in the raw pair";
    ASSERT_GE(after, 0.0) << "chessboard not found in the rectified pair";
    EXPECT_GT(before, 1.0);
    EXPECT_LT(after, 1.0);
}

// What is refused before OpenCV's YAML parser sees it, and what is not.
TEST(Calibration, YamlThatOpenCvWouldLoopOnIsRefused) {
    EXPECT_EQ(yaml_structure_problem("<?xml version=\"1.0\"?>\n  <a>1</a>\n"), "");
    EXPECT_EQ(yaml_structure_problem("{\n  \"a\": 1\n}\n"), "");
    EXPECT_EQ(yaml_structure_problem("%YAML:1.0\n---\n# note\n\na: 1\nb:\n   - 1\n"), "");
    EXPECT_EQ(yaml_structure_problem("\xEF\xBB\xBF%YAML:1.0\r\na: 1\r\n  ...\r\n"),
              "line 3: '...' ends a YAML document early; one document is read, to its end");
    EXPECT_EQ(yaml_structure_problem("%YAML:1.0\n  a: 1\n"),
              "line 2: the top level must start in column 0");
    EXPECT_EQ(yaml_structure_problem("%YAML:1.0\n---\n  a: 1\nb\n"),
              "line 3: the top level must start in column 0");
    EXPECT_EQ(yaml_structure_problem("%YAML:1.0\n--- a: 1\n"),
              "line 2: '---' must stand alone in column 0");
    EXPECT_EQ(yaml_structure_problem("%YAML:1.0\na: 1\n---\nb: 2\n"),
              "line 3: a second YAML document; one document is read");
}

}  // namespace
}  // namespace binofeat
