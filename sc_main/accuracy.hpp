// --accuracy: the run's stereo and trace matches against the generated sequence's ground truth.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "common/stats.hpp"
#include "eval/eval.hpp"
#include "io/io.hpp"
#include "io/results.hpp"
#include "scene/scene.hpp"

namespace binofeat::sim {

// Scores the matches with a tolerance of 1.5 px, as binofeat-eval's: precision, and recall over
// the correspondences the key points offered. A trace match needs its previous frame to be the
// camera frame before. Frames are scored as they are written; only the frames that finished
// count.
class AccuracyCounter {
  public:
    // The sequence as the scene source plays it: as long as its motion allows, then again.
    AccuracyCounter(SceneParams scene, const model::Stats& stats);

    // Processed frame `frame`'s features and matches, in frame order.
    void add(int frame, const std::vector<ImageFeatures>& images,
             const std::vector<Match>& matches);
    // stats.json's "accuracy".
    nlohmann::ordered_json json() const;

  private:
    struct Row {
        int frame;
        eval::MatchAccuracy stereo, trace;
    };
    const SceneGenerator scene_;
    const model::Stats& stats_;
    const eval::StereoTolerance tolerance_;
    std::vector<Row> rows_;
    std::vector<eval::Point> previous_left_;
    int previous_frame_ = -1;
};

}  // namespace binofeat::sim
