// binofeat-eval's output files (docs/evaluation.md lists every name and column).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "eval_run.hpp"

namespace binofeat::eval {

namespace {

std::string num(double v, int digits = 6) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

std::string png(const ImageU8& img) {
    std::vector<std::uint8_t> buf;
    cv::imencode(".png", to_mat(img), buf);
    return std::string(buf.begin(), buf.end());
}

bool drawn(const std::string& method) {
    return method == "fixed" || method == "ORB";
}

std::string matches_csv(const std::vector<const std::vector<PutativeMatch>*>& sets,
                        const std::vector<std::string>& methods) {
    std::string s = "method,x0,y0,x1,y1,correct\n";
    for (std::size_t i = 0; i < sets.size(); ++i) {
        for (const auto& m : *sets[i]) {
            s += methods[i] + ',' + num(m.p0.x) + ',' + num(m.p0.y) + ',' + num(m.p1.x) + ',' +
                 num(m.p1.y) + ',' + (m.correct ? "1" : "0") + '\n';
        }
    }
    return s;
}

std::string score_json(const Score& s) {
    return "\"recall\": " + num(s.recall()) + ", \"precision\": " + num(s.precision()) +
           ", \"matches\": " + std::to_string(s.matches) +
           ", \"correct\": " + std::to_string(s.correct) +
           ", \"correspondences\": " + std::to_string(s.correspondences);
}

std::string trace_json(const TraceResult& t) {
    std::ostringstream os;
    os << "\"" << t.method << "\": {\"keypoints0\": " << t.keypoints0
       << ", \"keypoints1\": " << t.keypoints1
       << ", \"default_threshold\": " << num(t.default_threshold) << ", "
       << score_json(t.at_default) << ", \"repeatability\": " << num(t.repeatability.rate)
       << ", \"best_f1\": {\"threshold\": " << num(t.best_f1.threshold)
       << ", \"recall\": " << num(t.best_f1.score.recall())
       << ", \"precision\": " << num(t.best_f1.score.precision()) << "}}";
    return os.str();
}

std::string stereo_json(const StereoResult& r) {
    std::ostringstream os;
    os << "\"" << r.method << "\": {\"keypoints_left\": " << r.keypoints_left
       << ", \"keypoints_right\": " << r.keypoints_right
       << ", \"default_threshold\": " << num(r.default_threshold)
       << ", \"correspondences\": " << r.score[1].correspondences;
    const char* tag[2] = {"threshold_only", "parallel"};
    for (int p = 1; p >= 0; --p) {
        os << ", \"precision_" << tag[p] << "\": " << num(r.score[p].precision()) << ", \"recall_"
           << tag[p] << "\": " << num(r.score[p].recall()) << ", \"matches_" << tag[p]
           << "\": " << r.score[p].matches << ", \"correct_" << tag[p]
           << "\": " << r.score[p].correct << ", \"matches_without_gt_" << tag[p]
           << "\": " << r.without_ground_truth[p];
    }
    os << "}";
    return os.str();
}

std::string error_json(const ErrorRow& e) {
    std::ostringstream os;
    os << "{\"variant\": \"" << e.variant
       << "\", \"response_frac_bits\": " << e.fx.response_frac_bits
       << ", \"integral_bits\": " << e.fx.integral_bits
       << ", \"omega_frac_bits\": " << e.fx.omega_frac_bits
       << ", \"keypoints_fixed\": " << e.agreement.a << ", \"keypoints_float\": " << e.agreement.b
       << ", \"keypoints_common\": " << e.agreement.common
       << ", \"keypoint_agreement\": " << num(e.agreement.keypoint_agreement())
       << ", \"descriptor_bit_agreement\": " << num(e.agreement.bit_agreement())
       << ", \"recall_fixed\": " << num(e.fixed.recall())
       << ", \"recall_float\": " << num(e.flt.recall())
       << ", \"precision_fixed\": " << num(e.fixed.precision())
       << ", \"precision_float\": " << num(e.flt.precision()) << "}";
    return os.str();
}

std::string summary_json(const std::vector<HomographyPair>& pairs,
                         const std::vector<StereoPair>& stereo, const EvalResults& res,
                         const EvalOptions& opt, const std::string& parameters_json,
                         double runtime_s) {
    std::ostringstream os;
    os << "{\n  \"program\": \"binofeat-eval\",\n  \"quick\": " << (opt.quick ? "true" : "false")
       << ",\n  \"runtime_s\": " << num(runtime_s)
       << ",\n  \"protocol\": {\"homography_tol_px\": " << num(opt.homography_tol)
       << ", \"stereo_disparity_tol_px\": " << num(opt.stereo_tol.disparity)
       << ", \"stereo_row_tol_px\": " << num(opt.stereo_tol.row)
       << ", \"repeatability_border_px\": " << num(opt.repeatability_border)
       << ", \"peer_default_threshold\": \"none (nearest neighbour)\"},\n"
       << "  \"parameters\": " << parameters_json << ",\n  \"homography\": {";
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const auto& p = pairs[i];
        os << (i ? "," : "") << "\n    \"" << p.name << "\": {\"image0\": \"" << p.name
           << "_0.png\", \"image1\": \"" << p.name << "_1.png\", \"H\": [";
        for (int k = 0; k < 9; ++k) os << (k ? ", " : "") << num(p.H.h[k], 10);
        os << "],\n      \"methods\": {";
        bool first = true;
        for (const auto& t : res.trace) {
            if (t.condition != p.name) continue;
            os << (first ? "" : ",") << "\n        " << trace_json(t);
            first = false;
        }
        os << "}}";
    }
    os << "\n  },\n  \"stereo\": {";
    for (std::size_t i = 0; i < stereo.size(); ++i) {
        const double thr = stereo[i].detector_threshold > 0 ? stereo[i].detector_threshold
                                                            : opt.algo.extractor.threshold;
        os << (i ? "," : "") << "\n    \"" << stereo[i].name << "\": {\"image0\": \""
           << stereo[i].name << "_0.png\", \"image1\": \"" << stereo[i].name
           << "_1.png\", \"detector_threshold\": " << num(thr) << ",\n      \"methods\": {";
        bool first = true;
        for (const auto& r : res.stereo) {
            if (r.dataset != stereo[i].name) continue;
            os << (first ? "" : ",") << "\n        " << stereo_json(r);
            first = false;
        }
        os << "}}";
    }
    os << "\n  },\n  \"error_analysis\": [";
    for (std::size_t i = 0; i < res.errors.size(); ++i) {
        os << (i ? "," : "") << "\n    " << error_json(res.errors[i]);
    }
    os << "\n  ]\n}\n";
    return os.str();
}

}  // namespace

std::vector<std::pair<std::string, std::string>> report(const std::vector<HomographyPair>& pairs,
                                                        const std::vector<StereoPair>& stereo,
                                                        const EvalResults& res,
                                                        const EvalOptions& opt,
                                                        const std::string& parameters_json,
                                                        double runtime_s) {
    std::vector<std::pair<std::string, std::string>> files;
    std::string pairs_csv = "name,kind,image0,image1\n";
    std::string rep = "condition,method,repeatability,keypoints\n";
    for (const auto& p : pairs) {
        pairs_csv += p.name + ",trace," + p.name + "_0.png," + p.name + "_1.png\n";
        files.push_back({p.name + "_0.png", png(p.image0)});
        files.push_back({p.name + "_1.png", png(p.image1)});
        std::string curves =
            "method,threshold,recall,one_minus_precision,correct,false,"
            "correspondences\n";
        std::vector<const std::vector<PutativeMatch>*> sets;
        std::vector<std::string> names;
        for (const auto& t : res.trace) {
            if (t.condition != p.name) continue;
            for (const auto& c : t.curve) {
                curves += t.method + ',' + num(c.threshold) + ',' + num(c.score.recall()) + ',' +
                          num(1 - c.score.precision()) + ',' + std::to_string(c.score.correct) +
                          ',' + std::to_string(c.score.false_matches()) + ',' +
                          std::to_string(c.score.correspondences) + '\n';
            }
            rep +=
                p.name + ',' + t.method + ',' + num(t.repeatability.rate) + ',' +
                std::to_string(std::min(t.repeatability.in_overlap0, t.repeatability.in_overlap1)) +
                '\n';
            if (drawn(t.method)) {
                sets.push_back(&t.accepted);
                names.push_back(t.method);
            }
        }
        files.push_back({"curves_" + p.name + ".csv", curves});
        files.push_back({"matches_" + p.name + ".csv", matches_csv(sets, names)});
    }
    for (const auto& s : stereo) {
        pairs_csv += s.name + ",stereo," + s.name + "_0.png," + s.name + "_1.png\n";
        files.push_back({s.name + "_0.png", png(s.left)});
        files.push_back({s.name + "_1.png", png(s.right)});
        std::string csv = "method,parallel_check,precision,recall,matches,correct\n";
        std::vector<const std::vector<PutativeMatch>*> sets;
        std::vector<std::string> names;
        for (const auto& r : res.stereo) {
            if (r.dataset != s.name) continue;
            for (int p = 0; p < 2; ++p) {
                csv += r.method + ',' + std::to_string(p) + ',' + num(r.score[p].precision()) +
                       ',' + num(r.score[p].recall()) + ',' + std::to_string(r.score[p].matches) +
                       ',' + std::to_string(r.score[p].correct) + '\n';
            }
            if (drawn(r.method)) {
                sets.push_back(&r.accepted);
                names.push_back(r.method);
            }
        }
        files.push_back({"stereo_" + s.name + ".csv", csv});
        files.push_back({"matches_" + s.name + ".csv", matches_csv(sets, names)});
    }
    std::string err =
        "variant,response_frac_bits,keypoint_agreement,descriptor_bit_agreement,recall_fixed,"
        "recall_float,precision_fixed,precision_float\n";
    for (const auto& e : res.errors) {
        err += e.variant + ',' + std::to_string(e.fx.response_frac_bits) + ',' +
               num(e.agreement.keypoint_agreement()) + ',' + num(e.agreement.bit_agreement()) +
               ',' + num(e.fixed.recall()) + ',' + num(e.flt.recall()) + ',' +
               num(e.fixed.precision()) + ',' + num(e.flt.precision()) + '\n';
    }
    files.push_back({"repeatability.csv", rep});
    files.push_back({"error_analysis.csv", err});
    files.push_back({"pairs.csv", pairs_csv});
    files.push_back(
        {"summary.json", summary_json(pairs, stereo, res, opt, parameters_json, runtime_s)});
    return files;
}

}  // namespace binofeat::eval
