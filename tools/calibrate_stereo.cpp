// Calibrates the stereo rig of Debian opencv-doc's chessboard pairs (left01..right14, 9x6 inner
// corners, square size 1), writes the calibration with save_stereo_calibration and reports the
// RMS reprojection error and the mean vertical offset |yL - yR| of matched corners before and
// after rectification with load_stereo_maps + remap.
//
// Usage: calibrate_stereo OUTPUT.yml [DATA_DIR]

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "algorithm/rectify.hpp"
#include "io/calibration.hpp"

namespace {

using binofeat::ImageU8;

const cv::Size kBoard(9, 6);
const char* const kDefaultDataDir = "/usr/share/doc/opencv-doc/examples/data";

// Chessboard corners with sub-pixel refinement; empty if the board is not found.
std::vector<cv::Point2f> find_corners(const cv::Mat& gray) {
    std::vector<cv::Point2f> corners;
    const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
    if (!cv::findChessboardCorners(gray, kBoard, corners, flags)) return {};
    cv::cornerSubPix(gray, corners, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
    return corners;
}

// The detector may number a pair's boards from opposite corners; bring right in line with left.
void align_order(const std::vector<cv::Point2f>& left, std::vector<cv::Point2f>& right) {
    const cv::Point2f dl = left.back() - left.front();
    const cv::Point2f dr = right.back() - right.front();
    if (dl.dot(dr) < 0) std::reverse(right.begin(), right.end());
}

struct Offset {
    double sum = 0;
    double max = 0;
    int count = 0;
    void add(const std::vector<cv::Point2f>& l, const std::vector<cv::Point2f>& r) {
        for (std::size_t i = 0; i < l.size(); ++i) {
            const double d = std::fabs(l[i].y - r[i].y);
            sum += d;
            max = std::max(max, d);
            ++count;
        }
    }
    double mean() const { return count > 0 ? sum / count : 0.0; }
};

ImageU8 to_image(const cv::Mat& gray) {
    ImageU8 img(gray.cols, gray.rows);
    for (int y = 0; y < gray.rows; ++y) {
        const std::uint8_t* p = gray.ptr<std::uint8_t>(y);
        std::copy(p, p + gray.cols, img.row(y));
    }
    return img;
}

cv::Mat to_mat(const ImageU8& img) {
    cv::Mat m(img.height, img.width, CV_8UC1);
    for (int y = 0; y < img.height; ++y) std::copy(img.row(y), img.row(y) + img.width, m.ptr(y));
    return m;
}

int run(const std::string& out_path, const std::string& dir) {
    cv::FileStorage list(dir + "/stereo_calib.xml", cv::FileStorage::READ);
    if (!list.isOpened()) {
        std::fprintf(stderr, "calibrate_stereo: cannot read %s/stereo_calib.xml\n", dir.c_str());
        return 1;
    }
    std::vector<std::string> names;
    for (const auto& node : list["imagelist"]) names.push_back(static_cast<std::string>(node));

    std::vector<cv::Mat> left_imgs, right_imgs;
    std::vector<std::vector<cv::Point2f>> left_pts, right_pts;
    cv::Size size;
    for (std::size_t i = 0; i + 1 < names.size(); i += 2) {
        const cv::Mat l = cv::imread(dir + "/" + names[i], cv::IMREAD_GRAYSCALE);
        const cv::Mat r = cv::imread(dir + "/" + names[i + 1], cv::IMREAD_GRAYSCALE);
        if (l.empty() || r.empty() || l.size() != r.size() || (!size.empty() && l.size() != size)) {
            std::fprintf(stderr, "skipping %s/%s: unreadable or size mismatch\n", names[i].c_str(),
                         names[i + 1].c_str());
            continue;
        }
        size = l.size();
        auto cl = find_corners(l);
        auto cr = find_corners(r);
        if (cl.empty() || cr.empty()) {
            std::fprintf(stderr, "skipping %s/%s: board not found\n", names[i].c_str(),
                         names[i + 1].c_str());
            continue;
        }
        align_order(cl, cr);
        left_imgs.push_back(l);
        right_imgs.push_back(r);
        left_pts.push_back(cl);
        right_pts.push_back(cr);
    }
    if (left_pts.size() < 3) {
        std::fprintf(stderr, "calibrate_stereo: only %zu usable pairs\n", left_pts.size());
        return 1;
    }

    std::vector<cv::Point3f> board;
    for (int y = 0; y < kBoard.height; ++y) {
        for (int x = 0; x < kBoard.width; ++x) board.emplace_back(x, y, 0.0f);
    }
    const std::vector<std::vector<cv::Point3f>> object(left_pts.size(), board);

    // Each camera alone first (standard 5-coefficient model), then both jointly.
    cv::Mat M1, D1, M2, D2, R, T, E, F;
    std::vector<cv::Mat> rv, tv;
    const double rms1 = cv::calibrateCamera(object, left_pts, size, M1, D1, rv, tv);
    const double rms2 = cv::calibrateCamera(object, right_pts, size, M2, D2, rv, tv);
    const double rms = cv::stereoCalibrate(
        object, left_pts, right_pts, M1, D1, M2, D2, size, R, T, E, F,
        cv::CALIB_USE_INTRINSIC_GUESS,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-6));
    binofeat::save_stereo_calibration(out_path, M1, D1, M2, D2, R, T, size.width, size.height);

    const binofeat::StereoMaps maps = binofeat::load_stereo_maps(out_path, size.width, size.height);
    Offset before, after;
    int rectified_pairs = 0;
    for (std::size_t i = 0; i < left_pts.size(); ++i) {
        before.add(left_pts[i], right_pts[i]);
        const cv::Mat l = to_mat(binofeat::remap(to_image(left_imgs[i]), maps.left));
        const cv::Mat r = to_mat(binofeat::remap(to_image(right_imgs[i]), maps.right));
        auto cl = find_corners(l);
        auto cr = find_corners(r);
        if (cl.empty() || cr.empty()) continue;
        align_order(cl, cr);
        after.add(cl, cr);
        ++rectified_pairs;
    }

    std::printf("pairs used: %zu of %zu, image %dx%d\n", left_pts.size(), names.size() / 2,
                size.width, size.height);
    std::printf("RMS reprojection error: left %.4f px, right %.4f px, stereo %.4f px\n", rms1, rms2,
                rms);
    std::printf("baseline |T| = %.4f squares\n", cv::norm(T));
    std::printf(
        "vertical offset |yL - yR| before rectification: mean %.3f px, max %.3f px "
        "(%d corners)\n",
        before.mean(), before.max, before.count);
    std::printf(
        "vertical offset |yL - yR| after rectification:  mean %.3f px, max %.3f px "
        "(%d corners, %d pairs re-detected)\n",
        after.mean(), after.max, after.count, rectified_pairs);
    std::printf("wrote %s\n", out_path.c_str());
    return after.count > 0 && after.mean() < 1.0 ? 0 : 2;
}

}  // namespace

const char* const kUsage =
    "usage: calibrate-stereo OUTPUT.yml [DATA_DIR]\n"
    "Calibrates the stereo rig of opencv-doc's chessboard pairs (DATA_DIR, default\n"
    "/usr/share/doc/opencv-doc/examples/data) and writes OUTPUT.yml (written whole).\n"
    "Exit status: 0 done, 1 bad arguments or an unreadable input, 2 the rectified corners are\n"
    "further than 1 px apart on average.\n";

int main(int argc, char** argv) {
    const std::string first = argc > 1 ? argv[1] : "";
    if (first == "--help" || first == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
    }
    if (argc < 2 || argc > 3 || first.rfind("-", 0) == 0) {
        std::fputs(kUsage, stderr);
        return 1;
    }
    try {
        return run(argv[1], argc == 3 ? argv[2] : kDefaultDataDir);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "calibrate_stereo: %s\n", e.what());
        return 1;
    }
}
