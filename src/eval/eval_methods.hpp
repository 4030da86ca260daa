// The methods binofeat-eval compares, and the image pairs it compares them on (docs/evaluation.md).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "algorithm/feature.hpp"
#include "algorithm/image.hpp"
#include "eval/eval.hpp"

namespace binofeat::eval {

// Key points of one image: positions for the metrics, and the descriptors the method's matcher
// needs (our records, or an OpenCV descriptor matrix with one row per point).
struct Detection {
    std::vector<Point> points;
    std::vector<Feature> features;
    cv::Mat descriptors;
};

// A detector, descriptor and nearest-neighbour matcher under evaluation. match() returns, for
// every query, the candidate its matcher chose; with `parallel` only those whose chosen candidate
// passes the parallel check (as the stereo core's output is checked). No distance threshold is
// applied: the caller sweeps or applies one.
class Method {
  public:
    virtual ~Method() = default;
    virtual std::string name() const = 0;
    virtual Detection detect(const ImageU8& img) const = 0;
    virtual std::vector<PutativeMatch> match(const Detection& queries, const Detection& candidates,
                                             bool parallel) const = 0;
    // The threshold of the headline figures; +infinity means plain nearest neighbour.
    virtual double default_threshold() const = 0;
    // The thresholds of the recall / 1-precision sweep for these matches.
    virtual std::vector<double> thresholds(const std::vector<PutativeMatch>& matches) const = 0;
};

// Our extractor (datapath in `params.extractor`) and match core: match_all() with the threshold
// check opened to 128, Trace kind without the parallel check, Stereo kind with it.
std::unique_ptr<Method> make_binofeat_method(const std::string& name, const AlgoParams& params);
// OpenCV "ORB" (1000 features), "SIFT", "AKAZE" or "BRISK" (defaults otherwise) with a brute-force
// nearest-neighbour matcher (Hamming, or L2 for SIFT); the parallel check uses `match`.
std::unique_ptr<Method> make_opencv_method(const std::string& name, const MatchParams& match);

cv::Mat to_mat(const ImageU8& img);  // a view, no copy
ImageU8 from_mat(const cv::Mat& m);  // 8-bit single channel

// An image pair related by a known homography (image 0 to image 1).
struct HomographyPair {
    std::string name;
    ImageU8 image0, image1;
    Homography H;
};

// A rectified stereo pair with ground-truth disparity per left pixel (NaN = unknown), and the
// detector threshold our extractor uses on it (0: the extractor's own).
struct StereoPair {
    std::string name;
    ImageU8 left, right;
    Plane<float> disparity;
    double detector_threshold = 0;
};

// graf (graf1.png, graf3.png, H1to3p.xml from `data_dir`), then blur, viewpoint, zoom_rotation,
// jpeg and brightness: frame 0's left image of the default SceneGenerator sequence and its
// transform (exact homography). Throws InputError for a missing or unreadable file.
std::vector<HomographyPair> homography_pairs(const std::string& data_dir);
// aloeL.jpg / aloeR.jpg halved with INTER_AREA, aloeGT.png halved by downscale_disparity(). The
// halved aloe is of low contrast for det(H): 13 key points at the default threshold 150, 984 at
// kAloeDetectorThreshold (below the 1024 records of a multi-buffer section).
constexpr double kAloeDetectorThreshold = 45;
StereoPair aloe_pair(const std::string& data_dir,
                     double detector_threshold = kAloeDetectorThreshold);
// Frame 0 of the default SceneGenerator sequence with its ground truth.
StereoPair scene_pair();

}  // namespace binofeat::eval
