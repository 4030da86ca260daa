#include "eval/eval.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <utility>

#include "io/file_storage.hpp"
#include "io/io.hpp"
#include "scene/scene.hpp"

namespace binofeat::eval {

namespace {

constexpr double kPi = 3.14159265358979323846;

double dist2(Point a, Point b) {
    const double dx = a.x - b.x, dy = a.y - b.y;
    return dx * dx + dy * dy;
}

bool ends_with(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool inside(Point p, int w, int h, double border) {
    return p.x >= border && p.y >= border && p.x <= w - 1 - border && p.y <= h - 1 - border;
}

}  // namespace

bool Homography::map(Point p, Point& out) const {
    return apply_homography(h.data(), p.x, p.y, out.x, out.y);
}

Homography Homography::inverse() const {
    const auto& m = h;
    Homography r;
    r.h = {m[4] * m[8] - m[5] * m[7], m[2] * m[7] - m[1] * m[8], m[1] * m[5] - m[2] * m[4],
           m[5] * m[6] - m[3] * m[8], m[0] * m[8] - m[2] * m[6], m[2] * m[3] - m[0] * m[5],
           m[3] * m[7] - m[4] * m[6], m[1] * m[6] - m[0] * m[7], m[0] * m[4] - m[1] * m[3]};
    const double det = m[0] * r.h[0] + m[1] * r.h[3] + m[2] * r.h[6];
    for (double& v : r.h) v /= det;
    return r;
}

Homography Homography::operator*(const Homography& o) const {
    Homography r;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k) s += h[3 * i + k] * o.h[3 * k + j];
            r.h[3 * i + j] = s;
        }
    }
    return r;
}

Homography Homography::translation(double dx, double dy) {
    Homography r;
    r.h[2] = dx;
    r.h[5] = dy;
    return r;
}

Homography Homography::similarity(double cx, double cy, double scale, double degrees) {
    // cv::getRotationMatrix2D's convention: positive angles turn counter-clockwise on screen.
    const double a = scale * std::cos(degrees * kPi / 180),
                 b = scale * std::sin(degrees * kPi / 180);
    Homography r;
    r.h = {a, b, (1 - a) * cx - b * cy, -b, a, b * cx + (1 - a) * cy, 0, 0, 1};
    return r;
}

Homography Homography::yaw(double focal, double cx, double cy, double yaw_degrees) {
    const double c = std::cos(yaw_degrees * kPi / 180), s = std::sin(yaw_degrees * kPi / 180);
    Homography k, kinv, rot;
    k.h = {focal, 0, cx, 0, focal, cy, 0, 0, 1};
    kinv = k.inverse();
    rot.h = {c, 0, s, 0, 1, 0, -s, 0, c};
    const Homography h0 = k * rot * kinv;
    Point centre;
    h0.map({cx, cy}, centre);
    return translation(cx - centre.x, cy - centre.y) * h0;
}

Homography load_homography(const std::string& path) {
    if (access(path.c_str(), R_OK) != 0) {
        throw InputError("cannot read homography '" + path + "': " + std::strerror(errno));
    }
    Homography H;
    const bool storage = ends_with(path, ".xml") || ends_with(path, ".yml") ||
                         ends_with(path, ".yaml") || ends_with(path, ".json");
    if (storage) {
        cv::Mat m;
        cv::FileStorage fs;
        const StorageOpen open = open_file_storage(fs, path, cv::FileStorage::READ);
        if (!open.problem.empty()) {
            throw InputError("homography file '" + path + "': " + open.problem);
        }
        try {
            const cv::FileNode root = fs.root();
            if (root.begin() != root.end()) (*root.begin()) >> m;
        } catch (const cv::Exception&) {
            m.release();
        }
        if (m.rows != 3 || m.cols != 3) {
            throw InputError("homography file '" + path + "' does not start with a 3x3 matrix");
        }
        m.convertTo(m, CV_64F);
        for (int i = 0; i < 9; ++i) H.h[i] = m.at<double>(i / 3, i % 3);
    } else {
        std::ifstream in(path);
        for (double& v : H.h) {
            if (!(in >> v)) throw InputError("homography file '" + path + "' needs 9 numbers");
        }
    }
    if (H.h[8] == 0) throw InputError("homography in '" + path + "' has h33 = 0");
    for (double& v : H.h) v /= H.h[8];
    return H;
}

bool homography_correct(Point p0, Point p1, const Homography& H, double tol) {
    Point q;
    return H.map(p0, q) && dist2(q, p1) <= tol * tol;
}

int homography_correspondences(const std::vector<Point>& kp0, const std::vector<Point>& kp1,
                               const Homography& H, double tol) {
    int n = 0;
    for (const Point& p : kp0) {
        Point q;
        if (!H.map(p, q)) continue;
        n += std::any_of(kp1.begin(), kp1.end(), [&](Point r) { return dist2(q, r) <= tol * tol; });
    }
    return n;
}

double Score::precision() const {
    return matches == 0 ? 1.0 : static_cast<double>(correct) / matches;
}

double Score::recall() const {
    return correspondences == 0 ? 0.0 : static_cast<double>(correct) / correspondences;
}

Score score_at(const std::vector<PutativeMatch>& matches, double threshold, int correspondences) {
    Score s;
    s.correspondences = correspondences;
    for (const auto& m : matches) {
        if (m.distance <= threshold) {
            ++s.matches;
            s.correct += m.correct;
        }
    }
    return s;
}

std::vector<CurvePoint> sweep(const std::vector<PutativeMatch>& matches,
                              const std::vector<double>& thresholds, int correspondences) {
    std::vector<CurvePoint> out;
    for (double t : thresholds) out.push_back({t, score_at(matches, t, correspondences)});
    return out;
}

std::vector<double> integer_thresholds(int max) {
    std::vector<double> t;
    for (int i = 0; i <= max; ++i) t.push_back(i);
    return t;
}

std::vector<double> range_thresholds(double max, int steps, bool integer) {
    std::vector<double> t;
    for (int k = 0; k <= steps; ++k) {
        double v = max * k / steps;
        if (integer) v = std::ceil(v);
        if (t.empty() || v > t.back()) t.push_back(v);
    }
    return t;
}

Repeatability repeatability(const std::vector<Point>& kp0, int w0, int h0,
                            const std::vector<Point>& kp1, int w1, int h1, const Homography& H,
                            double tol, double border) {
    const Homography inv = H.inverse();
    std::vector<Point> a, b;  // image-0 points mapped into image 1, image-1 points
    for (const Point& p : kp0) {
        Point q;
        if (inside(p, w0, h0, border) && H.map(p, q) && inside(q, w1, h1, border)) a.push_back(q);
    }
    for (const Point& p : kp1) {
        Point q;
        if (inside(p, w1, h1, border) && inv.map(p, q) && inside(q, w0, h0, border)) b.push_back(p);
    }
    std::vector<std::pair<double, std::pair<int, int>>> pairs;
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (std::size_t j = 0; j < b.size(); ++j) {
            const double d = dist2(a[i], b[j]);
            if (d <= tol * tol) pairs.push_back({d, {static_cast<int>(i), static_cast<int>(j)}});
        }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<char> used_a(a.size()), used_b(b.size());
    Repeatability r;
    for (const auto& [d, ij] : pairs) {
        if (used_a[ij.first] || used_b[ij.second]) continue;
        used_a[ij.first] = used_b[ij.second] = 1;
        ++r.repeated;
    }
    r.in_overlap0 = static_cast<int>(a.size());
    r.in_overlap1 = static_cast<int>(b.size());
    const int denom = std::min(r.in_overlap0, r.in_overlap1);
    r.rate = denom == 0 ? 0.0 : static_cast<double>(r.repeated) / denom;
    return r;
}

Plane<float> downscale_disparity(const ImageU8& gt, int factor) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Plane<float> out(gt.width / factor, gt.height / factor, nan);
    for (int y = 0; y < out.height; ++y) {
        for (int x = 0; x < out.width; ++x) {
            int sum = 0;
            bool known = true;
            for (int dy = 0; dy < factor; ++dy) {
                for (int dx = 0; dx < factor; ++dx) {
                    const int v = gt.at(x * factor + dx, y * factor + dy);
                    known = known && v != 0;
                    sum += v;
                }
            }
            if (known) out.at(x, y) = static_cast<float>(sum) / (factor * factor) / factor;
        }
    }
    return out;
}

float disparity_at(const Plane<float>& disparity, Point p) {
    const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
    if (x < 0 || y < 0 || x >= disparity.width || y >= disparity.height) {
        return std::numeric_limits<float>::quiet_NaN();
    }
    return disparity.at(x, y);
}

bool stereo_correct(Point left, Point right, const Plane<float>& disparity,
                    const StereoTolerance& tol) {
    const float d = disparity_at(disparity, left);
    return !std::isnan(d) && std::abs(left.x - right.x - d) <= tol.disparity &&
           std::abs(left.y - right.y) <= tol.row;
}

int stereo_correspondences(const std::vector<Point>& left, const std::vector<Point>& right,
                           const Plane<float>& disparity, const StereoTolerance& tol) {
    int n = 0;
    for (const Point& l : left) {
        const float d = disparity_at(disparity, l);
        if (std::isnan(d)) continue;
        n += std::any_of(right.begin(), right.end(), [&](Point r) {
            return std::abs(l.x - r.x - d) <= tol.disparity && std::abs(l.y - r.y) <= tol.row;
        });
    }
    return n;
}

bool trace_correct(Point current, Point previous, const Plane<float>& prev_x,
                   const Plane<float>& prev_y, double tol) {
    const float px = disparity_at(prev_x, current), py = disparity_at(prev_y, current);
    return !std::isnan(px) && !std::isnan(py) && std::abs(previous.x - px) <= tol &&
           std::abs(previous.y - py) <= tol;
}

int trace_correspondences(const std::vector<Point>& current, const std::vector<Point>& previous,
                          const Plane<float>& prev_x, const Plane<float>& prev_y, double tol) {
    int n = 0;
    for (const Point& c : current)
        n += std::any_of(previous.begin(), previous.end(),
                         [&](Point p) { return trace_correct(c, p, prev_x, prev_y, tol); });
    return n;
}

bool passes_parallel(Point left, Point right, const MatchParams& p) {
    const double disparity = left.x - right.x;
    return std::abs(left.y - right.y) <= p.parallel_tolerance && disparity >= 0 &&
           disparity <= p.max_disparity;
}

double Agreement::keypoint_agreement() const {
    return larger == 0 ? 1.0 : static_cast<double>(common) / larger;
}

double Agreement::bit_agreement() const {
    return bits_compared == 0 ? 1.0 : static_cast<double>(bits_equal) / bits_compared;
}

Agreement& Agreement::operator+=(const Agreement& o) {
    a += o.a;
    b += o.b;
    common += o.common;
    larger += o.larger;
    bits_equal += o.bits_equal;
    bits_compared += o.bits_compared;
    return *this;
}

Agreement compare_features(const std::vector<Feature>& a, const std::vector<Feature>& b) {
    std::map<std::pair<int, int>, const Feature*> at;
    for (const auto& f : b) at.emplace(std::make_pair(f.x, f.y), &f);
    Agreement r;
    r.a = static_cast<long>(a.size());
    r.b = static_cast<long>(b.size());
    r.larger = std::max(r.a, r.b);
    for (const auto& f : a) {
        const auto it = at.find({f.x, f.y});
        if (it == at.end()) continue;
        ++r.common;
        r.bits_equal += kBriefPairs - hamming(f.descriptor, it->second->descriptor);
        r.bits_compared += kBriefPairs;
    }
    return r;
}

}  // namespace binofeat::eval
