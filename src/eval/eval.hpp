// Accuracy metrics of binofeat-eval (docs/evaluation.md): Mikolajczyk and Schmid's recall versus
// 1-precision on image pairs related by a homography, detector repeatability, stereo precision and
// recall against ground-truth disparity, and fixed-point versus floating-point agreement. The
// functions work on plain key-point positions and putative matches, so the same code scores our
// extractor and OpenCV's.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "algorithm/feature.hpp"
#include "algorithm/image.hpp"

namespace binofeat::eval {

struct Point {
    double x = 0;
    double y = 0;
};

// A 3x3 row-major homography taking image-0 coordinates to image-1 coordinates (pixel centres at
// integer coordinates, as everywhere in BinoFeat).
struct Homography {
    std::array<double, 9> h{1, 0, 0, 0, 1, 0, 0, 0, 1};

    // False when p maps to infinity.
    bool map(Point p, Point& out) const;
    Homography inverse() const;
    Homography operator*(const Homography& o) const;  // (*this) after o

    static Homography translation(double dx, double dy);
    // Scale by `scale` and rotate by `degrees` (counter-clockwise on screen) about (cx, cy).
    static Homography similarity(double cx, double cy, double scale, double degrees);
    // K R K^-1 for a camera of focal length `focal` and principal point (cx, cy) turning about its
    // vertical axis by `yaw_degrees`, then translated so that (cx, cy) stays where it was.
    static Homography yaw(double focal, double cx, double cy, double yaw_degrees);
};

// Reads a homography: an OpenCV FileStorage file (XML / YAML) whose first top-level node is a 3x3
// matrix (opencv-doc's H1to3p.xml), or a text file of nine numbers (the Oxford data set's form).
// Throws InputError naming the file.
Homography load_homography(const std::string& path);

// A query key point of image 0, the nearest candidate of image 1 the matcher chose for it, their
// descriptor distance, and whether ground truth says the pair is correct.
struct PutativeMatch {
    Point p0, p1;
    double distance = 0;
    bool correct = false;
};

// Ground truth for homography pairs: a match is correct when H maps p0 within `tol` pixels
// (Euclidean) of p1.
bool homography_correct(Point p0, Point p1, const Homography& H, double tol);

// #correspondences of the protocol: key points of image 0 whose mapped position has at least one
// key point of image 1 within `tol` pixels. Not one-to-one: two image-0 points may share a
// neighbour.
int homography_correspondences(const std::vector<Point>& kp0, const std::vector<Point>& kp1,
                               const Homography& H, double tol);

// Counts of one operating point. A match is accepted when its distance <= the threshold.
struct Score {
    int matches = 0;  // accepted
    int correct = 0;  // accepted and correct
    int correspondences = 0;
    int false_matches() const { return matches - correct; }
    // correct / matches; 1 when nothing is accepted (no match, no false match).
    double precision() const;
    // correct / correspondences; 0 when there are no correspondences.
    double recall() const;
};

Score score_at(const std::vector<PutativeMatch>& matches, double threshold, int correspondences);

struct CurvePoint {
    double threshold = 0;
    Score score;
};

std::vector<CurvePoint> sweep(const std::vector<PutativeMatch>& matches,
                              const std::vector<double>& thresholds, int correspondences);
// 0, 1, ..., max: the integer thresholds of a Hamming distance of `max` bits.
std::vector<double> integer_thresholds(int max);
// steps + 1 thresholds max*k/steps for k = 0..steps (the last accepts every match); rounded to
// integers when `integer` (binary descriptors) and deduplicated.
std::vector<double> range_thresholds(double max, int steps, bool integer);

// Repeatability (Schmid et al.): the fraction of key points in the overlap region detected again
// within `tol` pixels. A key point is in the overlap when it lies at least `border` pixels inside
// its own image and H (or H^-1) maps it at least `border` pixels inside the other image.
// Repeated key points are paired one-to-one, greedily by increasing distance; rate = repeated /
// min(in_overlap0, in_overlap1), 0 when either is empty.
struct Repeatability {
    double rate = 0;
    int repeated = 0;
    int in_overlap0 = 0, in_overlap1 = 0;
};
Repeatability repeatability(const std::vector<Point>& kp0, int w0, int h0,
                            const std::vector<Point>& kp1, int w1, int h1, const Homography& H,
                            double tol, double border);

// Stereo ground truth: disparity xL - xR per left pixel, NaN where unknown.
struct StereoTolerance {
    double disparity = 1.5;  // |(xL - xR) - d| <= disparity
    double row = 1.5;        // |yL - yR| <= row
};

// Middlebury-style ground truth (8-bit, disparity in pixels of the full image, 0 = unknown)
// brought to an image shrunk by `factor` (cv::resize INTER_AREA): each factor x factor block
// becomes the mean of its disparities divided by `factor`, unknown if any of them is unknown.
Plane<float> downscale_disparity(const ImageU8& gt, int factor);
// The ground truth at the pixel nearest to p; NaN outside the plane or where unknown.
float disparity_at(const Plane<float>& disparity, Point p);
// Correct: the left point has ground truth d and the pair satisfies both tolerances. A match
// whose left point has no ground truth is not correct (it is occluded in the right view).
bool stereo_correct(Point left, Point right, const Plane<float>& disparity,
                    const StereoTolerance& tol);
// Left key points with ground truth that have a right key point within both tolerances of
// (xL - d, yL); not one-to-one.
int stereo_correspondences(const std::vector<Point>& left, const std::vector<Point>& right,
                           const Plane<float>& disparity, const StereoTolerance& tol);
// Trace matching against a generated sequence's ground truth: (prev_x, prev_y) is where a left
// pixel of frame n was in frame n - 1's left image (NaN where unknown). Correct: the previous
// point is within `tol` pixels of it in x and in y.
bool trace_correct(Point current, Point previous, const Plane<float>& prev_x,
                   const Plane<float>& prev_y, double tol);
// Current key points with ground truth that have a previous key point within `tol` of it.
int trace_correspondences(const std::vector<Point>& current, const std::vector<Point>& previous,
                          const Plane<float>& prev_x, const Plane<float>& prev_y, double tol);

// Matches, how many are correct, and how many correct ones there were to find.
struct MatchAccuracy {
    int matches = 0, correct = 0, correspondences = 0;
    double precision() const { return matches ? static_cast<double>(correct) / matches : 0; }
    double recall() const {
        return correspondences ? static_cast<double>(correct) / correspondences : 0;
    }
};

// The hardware's parallel check (match.hpp's passes_parallel) on real-valued coordinates:
// |yL - yR| <= tolerance and 0 <= xL - xR <= max_disparity.
bool passes_parallel(Point left, Point right, const MatchParams& p);

// Fixed-point versus floating-point key points of one image (or summed over several). Key points
// are the same when their (x, y) are; agreement = common / max(a, b) over the positions.
// Descriptor bits are compared over the common key points.
struct Agreement {
    long a = 0, b = 0, common = 0, larger = 0;
    long bits_equal = 0, bits_compared = 0;
    double keypoint_agreement() const;
    double bit_agreement() const;  // 1 when no key point is common
    Agreement& operator+=(const Agreement& o);
};
Agreement compare_features(const std::vector<Feature>& a, const std::vector<Feature>& b);

}  // namespace binofeat::eval
