#include "io/calibration.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <opencv2/calib3d.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "io/file_storage.hpp"
#include "io/io.hpp"

namespace binofeat {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
    throw InputError("calibration '" + path + "': " + problem);
}

std::string shape(const cv::Mat& m) {
    return std::to_string(m.rows) + "x" + std::to_string(m.cols);
}

std::string one_line(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

std::string number(double v) {
    if (std::isnan(v)) return "NaN";
    std::ostringstream os;
    os << std::setprecision(6) << v;
    return os.str();
}

cv::Mat read_matrix(const cv::FileStorage& fs, const std::string& path, const char* name) {
    const cv::FileNode node = fs[name];
    if (node.empty()) fail(path, std::string("missing matrix ") + name);
    // Every matrix here is small; the declared size is checked before OpenCV allocates it (it
    // takes a size that is not a number as a huge one: fuzzing found "cols: x" allocating 16 GB).
    if (!node.isMap()) fail(path, std::string(name) + " is not a matrix");
    if (!node["rows"].isInt() || !node["cols"].isInt())
        fail(path, std::string(name) + " is not a matrix (rows and cols must be integers)");
    const int rows = static_cast<int>(node["rows"]), cols = static_cast<int>(node["cols"]);
    if (rows < 1 || cols < 1 || rows > 16 || cols > 16) {
        fail(path, std::string(name) + " is " + std::to_string(rows) + "x" + std::to_string(cols) +
                       ", far from any calibration matrix");
    }
    cv::Mat m;
    try {
        node >> m;
    } catch (const std::exception&) {  // cv::Exception or another escaping OpenCV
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

void expect_finite(const std::string& path, const char* name, const cv::Mat& m) {
    for (int r = 0; r < m.rows; ++r) {
        for (int c = 0; c < m.cols; ++c) {
            if (!std::isfinite(m.at<double>(r, c))) {
                fail(path, std::string(name) + " holds " + number(m.at<double>(r, c)) + " (row " +
                               std::to_string(r) + ", column " + std::to_string(c) + ")");
            }
        }
    }
}

// [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0 and the principal point on the image.
void expect_camera(const std::string& path, const char* name, const cv::Mat& M, int width,
                   int height) {
    const double scale = cv::norm(M, cv::NORM_INF);
    const double det = cv::determinant(M);
    if (scale == 0 || std::fabs(det) <= kCalibrationLimits.singular * scale * scale * scale)
        fail(path, std::string(name) + " is singular");
    const double fx = M.at<double>(0, 0), fy = M.at<double>(1, 1);
    if (fx <= 0 || fy <= 0) {
        fail(path, std::string(name) + " has focal lengths fx = " + number(fx) +
                       ", fy = " + number(fy) + "; both must be positive");
    }
    const double tol = kCalibrationLimits.camera_form;
    if (std::fabs(M.at<double>(1, 0)) > tol * fy || std::fabs(M.at<double>(2, 0)) > tol ||
        std::fabs(M.at<double>(2, 1)) > tol || std::fabs(M.at<double>(2, 2) - 1) > tol) {
        fail(path, std::string(name) + " is not a camera matrix [fx s cx; 0 fy cy; 0 0 1]");
    }
    const double cx = M.at<double>(0, 2), cy = M.at<double>(1, 2);
    if (cx < 0 || cx > width || cy < 0 || cy > height) {
        fail(path, std::string(name) + " has its principal point at (" + number(cx) + ", " +
                       number(cy) + "), outside the " + std::to_string(width) + "x" +
                       std::to_string(height) + " image");
    }
}

void expect_distortion(const std::string& path, const char* name, const cv::Mat& D) {
    for (int i = 0; i < static_cast<int>(D.total()); ++i) {
        const double d = D.at<double>(i);
        if (std::fabs(d) > kCalibrationLimits.distortion) {
            fail(path, std::string(name) + " coefficient " + std::to_string(i) + " is " +
                           number(d) + ", beyond +-" + number(kCalibrationLimits.distortion));
        }
    }
}

void expect_rotation(const std::string& path, const char* name, const cv::Mat& R) {
    const double off = cv::norm(R.t() * R - cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF);
    const double det = cv::determinant(R);
    if (off > kCalibrationLimits.rotation) {
        fail(path, std::string(name) + " is not a rotation (R^T R differs from I by " +
                       number(off) + ")");
    }
    if (std::fabs(det - 1) > kCalibrationLimits.rotation) {
        fail(path, std::string(name) + " is not a rotation (determinant " + number(det) + ")");
    }
}

void expect_baseline(const std::string& path, const cv::Mat& T) {
    const double length = std::hypot(T.at<double>(0), T.at<double>(1), T.at<double>(2));
    if (!(length >= kCalibrationLimits.min_baseline)) {
        fail(path, "T has length " + number(length) + "; the cameras must be apart");
    }
    if (length > kCalibrationLimits.max_baseline) {
        fail(path, "T has length " + number(length) + ", beyond " +
                       number(kCalibrationLimits.max_baseline) + " (in the calibration's units)");
    }
}

int read_optional_int(const cv::FileStorage& fs, const std::string& path, const char* name,
                      int fallback) {
    const cv::FileNode node = fs[name];
    if (node.empty()) return fallback;
    if (!node.isInt()) fail(path, std::string(name) + " is not an integer");
    const int v = static_cast<int>(node);
    if (v <= 0) fail(path, std::string(name) + " is " + std::to_string(v) + ", not positive");
    return v;
}

RectifyMap make_map(const cv::Mat& M, const cv::Mat& D, const cv::Mat& R, const cv::Mat& P,
                    cv::Size size, int frac_bits) {
    cv::Mat map_x, map_y;
    cv::initUndistortRectifyMap(M, D, R, P, size, CV_32FC1, map_x, map_y);
    CV_Assert(map_x.isContinuous() && map_y.isContinuous());
    return RectifyMap::from_float(size.width, size.height, map_x.ptr<float>(), map_y.ptr<float>(),
                                  frac_bits);
}

void expect_in_view(const std::string& path, const char* camera, const char* fields,
                    const RectifyMap& map) {
    const double share = in_view_share(map);
    if (share < kCalibrationLimits.min_in_view) {
        fail(path, std::string("the ") + camera + " camera's rectified image (" + fields +
                       ", R, T) shows its source at only " + number(100 * share) +
                       "% of the pixels, less than " +
                       number(100 * kCalibrationLimits.min_in_view) + "%");
    }
}

StereoMaps maps_from_storage(const cv::FileStorage& fs, const std::string& path, int width,
                             int height, int frac_bits) {
    // fs[name] asserts a map at the top (fuzzing found a file holding a bare value).
    if (!fs.root().isMap()) fail(path, "holds no named matrices (M1, D1, ...)");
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

    const std::pair<const char*, const cv::Mat*> all[] = {{"M1", &M1}, {"D1", &D1}, {"M2", &M2},
                                                          {"D2", &D2}, {"R", &R},   {"T", &T}};
    for (const auto& [name, m] : all) expect_finite(path, name, *m);
    expect_camera(path, "M1", M1, width, height);
    expect_camera(path, "M2", M2, width, height);
    expect_distortion(path, "D1", D1);
    expect_distortion(path, "D2", D2);
    expect_rotation(path, "R", R);
    expect_baseline(path, T);

    const cv::Size size(width, height);
    cv::Mat R1, R2, P1, P2, Q;
    StereoMaps maps;
    try {
        cv::stereoRectify(M1, D1, M2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY,
                          0.0, size);
        maps.left = make_map(M1, D1, R1, P1, size, frac_bits);
        maps.right = make_map(M2, D2, R2, P2, size, frac_bits);
    } catch (const cv::Exception& e) {
        fail(path, "rectification failed (" + one_line(e.err) + ")");
    } catch (const std::exception& e) {
        fail(path, std::string("rectification failed (") + e.what() + ")");
    }
    expect_in_view(path, "left", "M1, D1", maps.left);
    expect_in_view(path, "right", "M2, D2", maps.right);
    return maps;
}

// Opens `source` (a path, or the text itself with MEMORY). Whatever OpenCV's parser lets out is
// a parse error (fuzzing found a std::length_error), and so is a parser that hangs or crashes
// (io/file_storage.hpp).
void open_storage(cv::FileStorage& fs, const std::string& source, int flags,
                  const std::string& path, const char* not_opened) {
    const StorageOpen open = open_file_storage(fs, source, flags);
    if (!open.problem.empty()) fail(path, open.problem);
    if (!open.opened) fail(path, not_opened);
}

// maps_from_storage, with anything OpenCV lets out while reading the nodes made an InputError.
StereoMaps read_maps(const cv::FileStorage& fs, const std::string& path, int width, int height,
                     int frac_bits) {
    try {
        return maps_from_storage(fs, path, width, height, frac_bits);
    } catch (const InputError&) {
        throw;
    } catch (const cv::Exception& e) {
        fail(path, "cannot read the file (" + one_line(e.err) + ")");
    } catch (const std::exception& e) {
        fail(path, std::string("cannot read the file (") + e.what() + ")");
    }
}

void check_request(const std::string& path, int width, int height, int frac_bits) {
    if (width <= 0 || height <= 0) {
        fail(path, "requested size " + std::to_string(width) + "x" + std::to_string(height) +
                       " is not positive");
    }
    if (frac_bits < 0 || frac_bits > RectifyMap::kMaxFracBits) {
        fail(path, "frac_bits " + std::to_string(frac_bits) + " outside 0.." +
                       std::to_string(RectifyMap::kMaxFracBits));
    }
}

}  // namespace

double in_view_share(const RectifyMap& map) {
    std::size_t inside = 0;
    for (std::size_t i = 0; i < map.src_x.size(); ++i) inside += map.inside(i) ? 1 : 0;
    return map.src_x.empty() ? 0.0
                             : static_cast<double>(inside) / static_cast<double>(map.src_x.size());
}

StereoMaps load_stereo_maps(const std::string& path, int width, int height, int frac_bits) {
    quiet_libraries();
    check_request(path, width, height, frac_bits);
    // Checked first so that a missing file gives our message, not OpenCV's log line.
    if (!std::ifstream(path).good()) fail(path, "cannot open file");
    cv::FileStorage fs;
    open_storage(fs, path, cv::FileStorage::READ, path, "cannot open file");
    return read_maps(fs, path, width, height, frac_bits);
}

StereoMaps stereo_maps_from_text(const std::string& text, const std::string& name, int width,
                                 int height, int frac_bits) {
    quiet_libraries();
    check_request(name, width, height, frac_bits);
    cv::FileStorage fs;
    open_storage(fs, text, cv::FileStorage::READ | cv::FileStorage::MEMORY, name,
                 "cannot parse file");
    return read_maps(fs, name, width, height, frac_bits);
}

void save_stereo_calibration(const std::string& path, const cv::Mat& M1, const cv::Mat& D1,
                             const cv::Mat& M2, const cv::Mat& D2, const cv::Mat& R,
                             const cv::Mat& T, int width, int height) {
    // Made in memory, in the format the file's extension names, then written whole (io.hpp).
    std::string text;
    try {
        cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
        fs << "image_width" << width << "image_height" << height;
        fs << "M1" << M1 << "D1" << D1 << "M2" << M2 << "D2" << D2 << "R" << R << "T" << T;
        text = fs.releaseAndGetString();
    } catch (const cv::Exception& e) {
        fail(path, "cannot write file (" + e.err + ")");
    }
    write_file_atomically(path, text);
}

}  // namespace binofeat
