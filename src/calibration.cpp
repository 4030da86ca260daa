#include "calibration.hpp"

#include <fstream>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

namespace binofeat {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
    throw std::runtime_error("stereo calibration " + path + ": " + problem);
}

std::string shape(const cv::Mat& m) {
    return std::to_string(m.rows) + "x" + std::to_string(m.cols);
}

cv::Mat read_matrix(const cv::FileStorage& fs, const std::string& path, const char* name) {
    const cv::FileNode node = fs[name];
    if (node.empty()) fail(path, std::string("missing matrix ") + name);
    cv::Mat m;
    try {
        node >> m;
    } catch (const cv::Exception&) {
        fail(path, std::string(name) + " is not a matrix");
    }
    if (m.empty()) fail(path, std::string(name) + " is not a matrix");
    if (m.channels() != 1) fail(path, std::string(name) + " has more than one channel");
    m.convertTo(m, CV_64F);
    return m;
}

void expect_shape(const std::string& path, const char* name, const cv::Mat& m, int rows, int cols) {
    if (m.rows != rows || m.cols != cols) {
        fail(path, std::string(name) + " is " + shape(m) + ", expected " + std::to_string(rows) +
                       "x" + std::to_string(cols));
    }
}

void expect_vector(const std::string& path, const char* name, const cv::Mat& m) {
    const int n = static_cast<int>(m.total());
    const bool is_vector = m.rows == 1 || m.cols == 1;
    if (!is_vector || (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)) {
        fail(path, std::string(name) + " is " + shape(m) +
                       ", expected a vector of 4, 5, 8, 12 or 14 distortion coefficients");
    }
}

int read_optional_int(const cv::FileStorage& fs, const std::string& path, const char* name,
                      int fallback) {
    const cv::FileNode node = fs[name];
    if (node.empty()) return fallback;
    if (!node.isInt()) fail(path, std::string(name) + " is not an integer");
    return static_cast<int>(node);
}

RectifyMap make_map(const cv::Mat& M, const cv::Mat& D, const cv::Mat& R, const cv::Mat& P,
                    cv::Size size, int frac_bits) {
    cv::Mat map_x, map_y;
    cv::initUndistortRectifyMap(M, D, R, P, size, CV_32FC1, map_x, map_y);
    CV_Assert(map_x.isContinuous() && map_y.isContinuous());
    return RectifyMap::from_float(size.width, size.height, map_x.ptr<float>(), map_y.ptr<float>(),
                                  frac_bits);
}

}  // namespace

StereoMaps load_stereo_maps(const std::string& path, int width, int height, int frac_bits) {
    if (width <= 0 || height <= 0) {
        fail(path, "requested size " + std::to_string(width) + "x" + std::to_string(height) +
                       " is not positive");
    }
    if (frac_bits < 0 || frac_bits > RectifyMap::kMaxFracBits) {
        fail(path, "frac_bits " + std::to_string(frac_bits) + " outside 0.." +
                       std::to_string(RectifyMap::kMaxFracBits));
    }
    // Checked first so that a missing file gives our message, not OpenCV's log line.
    if (!std::ifstream(path).good()) fail(path, "cannot open file");
    cv::FileStorage fs;
    try {
        if (!fs.open(path, cv::FileStorage::READ)) fail(path, "cannot open file");
    } catch (const cv::Exception& e) {
        fail(path, "cannot parse file (" + e.msg + ")");
    }
    const cv::Mat M1 = read_matrix(fs, path, "M1");
    const cv::Mat D1 = read_matrix(fs, path, "D1");
    const cv::Mat M2 = read_matrix(fs, path, "M2");
    const cv::Mat D2 = read_matrix(fs, path, "D2");
    const cv::Mat R = read_matrix(fs, path, "R");
    cv::Mat T = read_matrix(fs, path, "T");
    expect_shape(path, "M1", M1, 3, 3);
    expect_shape(path, "M2", M2, 3, 3);
    expect_shape(path, "R", R, 3, 3);
    expect_vector(path, "D1", D1);
    expect_vector(path, "D2", D2);
    if (T.total() != 3 || (T.rows != 1 && T.cols != 1)) {
        fail(path, "T is " + shape(T) + ", expected 3x1");
    }
    T = T.reshape(1, 3);

    const int file_w = read_optional_int(fs, path, "image_width", width);
    const int file_h = read_optional_int(fs, path, "image_height", height);
    if (file_w != width || file_h != height) {
        fail(path, "calibrated for " + std::to_string(file_w) + "x" + std::to_string(file_h) +
                       ", requested " + std::to_string(width) + "x" + std::to_string(height));
    }

    const cv::Size size(width, height);
    cv::Mat R1, R2, P1, P2, Q;
    try {
        cv::stereoRectify(M1, D1, M2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY,
                          0.0, size);
        StereoMaps maps;
        maps.left = make_map(M1, D1, R1, P1, size, frac_bits);
        maps.right = make_map(M2, D2, R2, P2, size, frac_bits);
        return maps;
    } catch (const cv::Exception& e) {
        fail(path, "rectification failed (" + e.msg + ")");
    }
}

void save_stereo_calibration(const std::string& path, const cv::Mat& M1, const cv::Mat& D1,
                             const cv::Mat& M2, const cv::Mat& D2, const cv::Mat& R,
                             const cv::Mat& T, int width, int height) {
    cv::FileStorage fs;
    try {
        if (!fs.open(path, cv::FileStorage::WRITE)) fail(path, "cannot open file for writing");
        fs << "image_width" << width << "image_height" << height;
        fs << "M1" << M1 << "D1" << D1 << "M2" << M2 << "D2" << D2 << "R" << R << "T" << T;
        fs.release();
    } catch (const cv::Exception& e) {
        fail(path, "cannot write file (" + e.msg + ")");
    }
}

}  // namespace binofeat
