#include "eval/eval_methods.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "algorithm/extractor.hpp"
#include "algorithm/match.hpp"
#include "io/algo_params.hpp"
#include "io/io.hpp"
#include "scene/scene.hpp"

namespace binofeat::eval {

namespace {

class BinofeatMethod : public Method {
  public:
    BinofeatMethod(std::string name, const AlgoParams& params)
        : name_(std::move(name)), params_(params) {}
    std::string name() const override { return name_; }

    Detection detect(const ImageU8& img) const override {
        validate(params_, img.width, img.height);
        Detection d;
        d.features = extract(img, params_.extractor);
        for (const auto& f : d.features) d.points.push_back({double(f.x), double(f.y)});
        return d;
    }

    std::vector<PutativeMatch> match(const Detection& queries, const Detection& candidates,
                                     bool parallel) const override {
        MatchParams p = params_.match;
        p.hamming_threshold = kBriefPairs;
        std::vector<PutativeMatch> out;
        for (const Match& m : match_all(queries.features, candidates.features,
                                        parallel ? MatchKind::Stereo : MatchKind::Trace, 0, p)) {
            out.push_back(
                {{double(m.x0), double(m.y0)}, {double(m.x1), double(m.y1)}, double(m.distance)});
        }
        return out;
    }

    double default_threshold() const override { return params_.match.hamming_threshold; }
    std::vector<double> thresholds(const std::vector<PutativeMatch>&) const override {
        return integer_thresholds(kBriefPairs);
    }

  private:
    std::string name_;
    AlgoParams params_;
};

class OpenCvMethod : public Method {
  public:
    OpenCvMethod(std::string name, cv::Ptr<cv::Feature2D> f2d, int norm, const MatchParams& p)
        : name_(std::move(name)), f2d_(std::move(f2d)), norm_(norm), match_(p) {}
    std::string name() const override { return name_; }

    Detection detect(const ImageU8& img) const override {
        std::vector<cv::KeyPoint> kps;
        Detection d;
        f2d_->detectAndCompute(to_mat(img), cv::noArray(), kps, d.descriptors);
        for (const auto& k : kps) d.points.push_back({k.pt.x, k.pt.y});
        return d;
    }

    std::vector<PutativeMatch> match(const Detection& queries, const Detection& candidates,
                                     bool parallel) const override {
        std::vector<PutativeMatch> out;
        if (queries.descriptors.empty() || candidates.descriptors.empty()) return out;
        std::vector<cv::DMatch> dm;
        cv::BFMatcher(norm_).match(queries.descriptors, candidates.descriptors, dm);
        for (const auto& m : dm) {
            const PutativeMatch pm{queries.points[m.queryIdx], candidates.points[m.trainIdx],
                                   m.distance};
            if (!parallel || passes_parallel(pm.p0, pm.p1, match_)) out.push_back(pm);
        }
        return out;
    }

    double default_threshold() const override { return std::numeric_limits<double>::infinity(); }
    std::vector<double> thresholds(const std::vector<PutativeMatch>& matches) const override {
        double max = 0;
        for (const auto& m : matches) max = std::max(max, m.distance);
        return range_thresholds(max, 30, norm_ == cv::NORM_HAMMING);
    }

  private:
    std::string name_;
    cv::Ptr<cv::Feature2D> f2d_;
    int norm_;
    MatchParams match_;
};

ImageU8 warp(const ImageU8& img, const Homography& H) {
    cv::Mat h(3, 3, CV_64F, const_cast<double*>(H.h.data())), out;
    cv::warpPerspective(to_mat(img), out, h, cv::Size(img.width, img.height), cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT, cv::Scalar(0));
    return from_mat(out);
}

ImageU8 halve(const ImageU8& img) {
    cv::Mat out;
    cv::resize(to_mat(img), out, cv::Size(img.width / 2, img.height / 2), 0, 0, cv::INTER_AREA);
    return from_mat(out);
}

}  // namespace

std::unique_ptr<Method> make_binofeat_method(const std::string& name, const AlgoParams& params) {
    return std::make_unique<BinofeatMethod>(name, params);
}

std::unique_ptr<Method> make_opencv_method(const std::string& name, const MatchParams& match) {
    if (name == "ORB") {
        return std::make_unique<OpenCvMethod>(name, cv::ORB::create(1000), cv::NORM_HAMMING, match);
    }
    if (name == "SIFT") {
        return std::make_unique<OpenCvMethod>(name, cv::SIFT::create(), cv::NORM_L2, match);
    }
    if (name == "AKAZE") {
        return std::make_unique<OpenCvMethod>(name, cv::AKAZE::create(), cv::NORM_HAMMING, match);
    }
    if (name == "BRISK") {
        return std::make_unique<OpenCvMethod>(name, cv::BRISK::create(), cv::NORM_HAMMING, match);
    }
    throw std::invalid_argument("unknown OpenCV method '" + name + "'");
}

cv::Mat to_mat(const ImageU8& img) {
    return cv::Mat(img.height, img.width, CV_8U, const_cast<std::uint8_t*>(img.data.data()));
}

ImageU8 from_mat(const cv::Mat& m) {
    ImageU8 img(m.cols, m.rows);
    for (int y = 0; y < m.rows; ++y) std::memcpy(img.row(y), m.ptr<std::uint8_t>(y), m.cols);
    return img;
}

std::vector<HomographyPair> homography_pairs(const std::string& data_dir) {
    std::vector<HomographyPair> pairs;
    pairs.push_back({"graf", load_grey(data_dir + "/graf1.png"), load_grey(data_dir + "/graf3.png"),
                     load_homography(data_dir + "/H1to3p.xml")});

    const ImageU8 base = SceneGenerator(SceneParams{}).render(0, false).left;
    const double cx = (base.width - 1) / 2.0, cy = (base.height - 1) / 2.0;
    const cv::Mat b = to_mat(base);
    cv::Mat m;
    cv::GaussianBlur(b, m, cv::Size(0, 0), 2.0);
    pairs.push_back({"blur", base, from_mat(m), Homography{}});
    const Homography view = Homography::yaw(SceneParams{}.focal_px, cx, cy, 25.0);
    pairs.push_back({"viewpoint", base, warp(base, view), view});
    const Homography zr = Homography::similarity(cx, cy, 1.3, 30.0);
    pairs.push_back({"zoom_rotation", base, warp(base, zr), zr});
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", b, jpeg, {cv::IMWRITE_JPEG_QUALITY, 20});
    pairs.push_back({"jpeg", base, from_mat(cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE)), {}});
    b.convertTo(m, CV_8U, 1.0, 40.0);
    pairs.push_back({"brightness", base, from_mat(m), Homography{}});
    return pairs;
}

StereoPair aloe_pair(const std::string& data_dir, double detector_threshold) {
    const ImageU8 left = load_grey(data_dir + "/aloeL.jpg");
    const ImageU8 right = load_grey(data_dir + "/aloeR.jpg");
    const ImageU8 gt = load_grey(data_dir + "/aloeGT.png");
    if (gt.width != left.width || gt.height != left.height || right.width != left.width ||
        right.height != left.height) {
        throw InputError("aloeL.jpg, aloeR.jpg and aloeGT.png in '" + data_dir +
                         "' differ in size");
    }
    return {"aloe", halve(left), halve(right), downscale_disparity(gt, 2), detector_threshold};
}

StereoPair scene_pair() {
    SceneFrame f = SceneGenerator(SceneParams{}).render(0, true);
    return {"scene", std::move(f.left), std::move(f.right), std::move(f.disparity), 0};
}

}  // namespace binofeat::eval
