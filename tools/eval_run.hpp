// binofeat-eval's evaluation: every method on every pair, the error analysis, and the files that
// report them (formats in docs/evaluation.md).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "eval/eval.hpp"
#include "eval/eval_methods.hpp"

namespace binofeat::eval {

struct EvalOptions {
    AlgoParams algo;
    double homography_tol = 3.0;  // pixels
    StereoTolerance stereo_tol;
    double repeatability_border = kBorder;  // pixels kept from each image edge for the overlap
    bool quick = false;  // ORB as the only peer, error analysis default + response_frac_0
};

// One method on one homography pair.
struct TraceResult {
    std::string condition, method;
    int keypoints0 = 0, keypoints1 = 0;
    double default_threshold = 0;
    Score at_default;
    std::vector<CurvePoint> curve;
    CurvePoint best_f1;
    Repeatability repeatability;
    std::vector<PutativeMatch> accepted;  // at the default threshold
};

// One method on one stereo pair, without ([0]) and with ([1]) the parallel check.
struct StereoResult {
    std::string dataset, method;
    int keypoints_left = 0, keypoints_right = 0;
    double default_threshold = 0;
    Score score[2];
    int without_ground_truth[2] = {0, 0};  // accepted matches whose left point has none
    std::vector<PutativeMatch> accepted;   // with the parallel check
};

// Fixed-point variant against the float datapath, pooled over the homography pairs.
struct ErrorRow {
    std::string variant;
    FixedPointFormat fx;
    Agreement agreement;
    Score fixed, flt;
};

struct EvalResults {
    std::vector<TraceResult> trace;
    std::vector<StereoResult> stereo;
    std::vector<ErrorRow> errors;
};

EvalResults evaluate(const std::vector<HomographyPair>& pairs,
                     const std::vector<StereoPair>& stereo, const EvalOptions& opt);

// Every output file as (name, content); `parameters_json` goes into summary.json as it is.
std::vector<std::pair<std::string, std::string>> report(const std::vector<HomographyPair>& pairs,
                                                        const std::vector<StereoPair>& stereo,
                                                        const EvalResults& results,
                                                        const EvalOptions& opt,
                                                        const std::string& parameters_json,
                                                        double runtime_s);

}  // namespace binofeat::eval
