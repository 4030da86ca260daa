#include "eval_run.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>

namespace binofeat::eval {

namespace {

std::vector<std::unique_ptr<Method>> methods(const EvalOptions& opt) {
    std::vector<std::unique_ptr<Method>> m;
    AlgoParams fixed = opt.algo, flt = opt.algo;
    fixed.extractor.datapath = Datapath::Fixed;
    flt.extractor.datapath = Datapath::Float;
    m.push_back(make_binofeat_method("fixed", fixed));
    m.push_back(make_binofeat_method("float", flt));
    const std::vector<std::string> peers =
        opt.quick ? std::vector<std::string>{"ORB"}
                  : std::vector<std::string>{"ORB", "SIFT", "AKAZE", "BRISK"};
    for (const auto& p : peers) m.push_back(make_opencv_method(p, opt.algo.match));
    return m;
}

double f1(const Score& s) {
    const double p = s.precision(), r = s.recall();
    return p + r == 0 ? 0 : 2 * p * r / (p + r);
}

std::vector<PutativeMatch> accepted(const std::vector<PutativeMatch>& m, double threshold) {
    std::vector<PutativeMatch> out;
    for (const auto& x : m) {
        if (x.distance <= threshold) out.push_back(x);
    }
    return out;
}

// Detection of the image-0 side is shared by the generated pairs (one base image): cached by
// content.
class DetectionCache {
  public:
    const Detection& get(const Method& m, const ImageU8& img) {
        for (const auto& e : entries_) {
            if (e.method == m.name() && e.image->width == img.width && e.image->data == img.data) {
                return e.detection;
            }
        }
        entries_.push_back({m.name(), &img, m.detect(img)});
        return entries_.back().detection;
    }

  private:
    struct Entry {
        std::string method;
        const ImageU8* image;
        Detection detection;
    };
    std::deque<Entry> entries_;
};

TraceResult evaluate_trace(const HomographyPair& pair, const Method& method, const Detection& d0,
                           const Detection& d1, const EvalOptions& opt) {
    TraceResult r;
    r.condition = pair.name;
    r.method = method.name();
    r.keypoints0 = static_cast<int>(d0.points.size());
    r.keypoints1 = static_cast<int>(d1.points.size());
    auto matches = method.match(d0, d1, false);
    for (auto& m : matches) m.correct = homography_correct(m.p0, m.p1, pair.H, opt.homography_tol);
    const int corr = homography_correspondences(d0.points, d1.points, pair.H, opt.homography_tol);
    r.default_threshold = method.default_threshold();
    r.at_default = score_at(matches, r.default_threshold, corr);
    r.curve = sweep(matches, method.thresholds(matches), corr);
    for (const auto& c : r.curve) {
        if (f1(c.score) > f1(r.best_f1.score)) r.best_f1 = c;
    }
    r.repeatability = repeatability(d0.points, pair.image0.width, pair.image0.height, d1.points,
                                    pair.image1.width, pair.image1.height, pair.H,
                                    opt.homography_tol, opt.repeatability_border);
    r.accepted = accepted(matches, r.default_threshold);
    return r;
}

StereoResult evaluate_stereo(const StereoPair& pair, const Method& method, const EvalOptions& opt) {
    StereoResult r;
    r.dataset = pair.name;
    r.method = method.name();
    const Detection dl = method.detect(pair.left), dr = method.detect(pair.right);
    r.keypoints_left = static_cast<int>(dl.points.size());
    r.keypoints_right = static_cast<int>(dr.points.size());
    r.default_threshold = method.default_threshold();
    const int corr = stereo_correspondences(dl.points, dr.points, pair.disparity, opt.stereo_tol);
    for (int parallel = 0; parallel < 2; ++parallel) {
        auto matches = accepted(method.match(dl, dr, parallel), r.default_threshold);
        for (auto& m : matches) {
            m.correct = stereo_correct(m.p0, m.p1, pair.disparity, opt.stereo_tol);
            r.without_ground_truth[parallel] += std::isnan(disparity_at(pair.disparity, m.p0));
        }
        r.score[parallel] = score_at(matches, r.default_threshold, corr);
        if (parallel) r.accepted = std::move(matches);
    }
    return r;
}

struct Variant {
    std::string name;
    FixedPointFormat fx;
};

// The default widths, then one width narrowed at a time.
std::vector<Variant> variants(const FixedPointFormat& def, bool quick) {
    std::vector<Variant> v = {{"default", def}};
    auto add = [&](const char* prefix, int FixedPointFormat::*field, int bits) {
        FixedPointFormat fx = def;
        fx.*field = bits;
        v.push_back({prefix + std::to_string(bits), fx});
    };
    for (int b : quick ? std::vector<int>{0} : std::vector<int>{6, 4, 2, 0}) {
        add("response_frac_", &FixedPointFormat::response_frac_bits, b);
    }
    if (quick) return v;
    for (int b : {21, 18, 16}) add("integral_", &FixedPointFormat::integral_bits, b);
    for (int b : {6, 4, 2}) add("omega_frac_", &FixedPointFormat::omega_frac_bits, b);
    return v;
}

// Scores of `method` at its default threshold, pooled over the pairs.
Score pooled_trace(const std::vector<HomographyPair>& pairs, const Method& method,
                   const EvalOptions& opt, DetectionCache& cache) {
    Score total;
    for (const auto& pair : pairs) {
        const Detection& d0 = cache.get(method, pair.image0);
        const Detection& d1 = cache.get(method, pair.image1);
        const Score s = evaluate_trace(pair, method, d0, d1, opt).at_default;
        total.matches += s.matches;
        total.correct += s.correct;
        total.correspondences += s.correspondences;
    }
    return total;
}

// `cache` holds evaluate()'s detections: the float datapath and the default variant, named as
// there, are not extracted again.
std::vector<ErrorRow> error_analysis(const std::vector<HomographyPair>& pairs,
                                     const EvalOptions& opt, DetectionCache& cache) {
    std::vector<const ImageU8*> images;  // each distinct image once: the generated pairs share one
    for (const auto& p : pairs) {
        for (const ImageU8* img : {&p.image0, &p.image1}) {
            if (std::none_of(images.begin(), images.end(),
                             [&](const ImageU8* i) { return i->data == img->data; })) {
                images.push_back(img);
            }
        }
    }
    AlgoParams flt = opt.algo;
    flt.extractor.datapath = Datapath::Float;
    const auto float_method = make_binofeat_method("float", flt);
    const Score float_score = pooled_trace(pairs, *float_method, opt, cache);
    std::vector<ErrorRow> rows;
    const auto vs = variants(opt.algo.extractor.fx, opt.quick);
    for (std::size_t i = 0; i < vs.size(); ++i) {
        AlgoParams fixed = opt.algo;
        fixed.extractor.datapath = Datapath::Fixed;
        fixed.extractor.fx = vs[i].fx;
        const auto method = make_binofeat_method(i == 0 ? "fixed" : "fixed/" + vs[i].name, fixed);
        ErrorRow row{
            vs[i].name, vs[i].fx, {}, pooled_trace(pairs, *method, opt, cache), float_score};
        for (const ImageU8* img : images) {
            row.agreement += compare_features(cache.get(*method, *img).features,
                                              cache.get(*float_method, *img).features);
        }
        rows.push_back(row);
    }
    return rows;
}

}  // namespace

EvalResults evaluate(const std::vector<HomographyPair>& pairs,
                     const std::vector<StereoPair>& stereo, const EvalOptions& opt) {
    EvalResults res;
    DetectionCache cache;
    for (const auto& method : methods(opt)) {
        for (const auto& pair : pairs) {
            const Detection& d0 = cache.get(*method, pair.image0);
            const Detection& d1 = cache.get(*method, pair.image1);
            res.trace.push_back(evaluate_trace(pair, *method, d0, d1, opt));
        }
    }
    for (const auto& pair : stereo) {
        EvalOptions o = opt;
        if (pair.detector_threshold > 0) o.algo.extractor.threshold = pair.detector_threshold;
        for (const auto& method : methods(o)) {
            res.stereo.push_back(evaluate_stereo(pair, *method, o));
        }
    }
    res.errors = error_analysis(pairs, opt, cache);
    return res;
}

}  // namespace binofeat::eval
