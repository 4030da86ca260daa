#include "accuracy.hpp"

#include <algorithm>
#include <utility>

namespace binofeat::sim {

namespace {

SceneParams longest(SceneParams scene) {
    scene.frames = std::max(scene.frames, SceneGenerator::max_frames(scene));
    return scene;
}

}  // namespace

AccuracyCounter::AccuracyCounter(SceneParams scene, const model::Stats& stats)
    : scene_(longest(scene)), stats_(stats) {}

void AccuracyCounter::add(int frame, const std::vector<ImageFeatures>& images,
                          const std::vector<Match>& matches) {
    using eval::Point;
    std::vector<Point> left, right;
    for (const ImageFeatures& image : images)
        for (const Feature& feature : image.features)
            (image.camera == 'L' ? left : right)
                .push_back({static_cast<double>(feature.x), static_cast<double>(feature.y)});
    const auto& frames = stats_.frames();
    const auto index = static_cast<std::size_t>(frame);
    if (index < frames.size() && frames[index].camera_frame >= 0) {
        Row row{frame, {}, {}};
        const int camera_frame = frames[index].camera_frame;
        const int length = scene_.params().frames;
        const SceneFrame truth = scene_.render(camera_frame % length, true);
        const bool has_previous = index > 0 && frames[index - 1].camera_frame == camera_frame - 1 &&
                                  camera_frame % length != 0;
        const std::vector<Point> none;
        const std::vector<Point>& previous = previous_frame_ == frame - 1 ? previous_left_ : none;
        row.stereo.correspondences +=
            eval::stereo_correspondences(left, right, truth.disparity, tolerance_);
        if (has_previous)
            row.trace.correspondences += eval::trace_correspondences(left, previous, truth.prev_x,
                                                                     truth.prev_y, tolerance_.row);
        for (const Match& match : matches) {
            const Point first{static_cast<double>(match.x0), static_cast<double>(match.y0)},
                second{static_cast<double>(match.x1), static_cast<double>(match.y1)};
            if (match.kind == MatchKind::Stereo) {
                ++row.stereo.matches;
                row.stereo.correct +=
                    eval::stereo_correct(first, second, truth.disparity, tolerance_);
            } else if (has_previous) {
                ++row.trace.matches;
                row.trace.correct +=
                    eval::trace_correct(first, second, truth.prev_x, truth.prev_y, tolerance_.row);
            }
        }
        rows_.push_back(row);
    }
    previous_left_ = std::move(left);
    previous_frame_ = frame;
}

nlohmann::ordered_json AccuracyCounter::json() const {
    eval::MatchAccuracy stereo, trace;
    const auto& frames = stats_.frames();
    for (const Row& row : rows_) {
        if (!frames[static_cast<std::size_t>(row.frame)].done) continue;
        stereo.matches += row.stereo.matches;
        stereo.correct += row.stereo.correct;
        stereo.correspondences += row.stereo.correspondences;
        trace.matches += row.trace.matches;
        trace.correct += row.trace.correct;
        trace.correspondences += row.trace.correspondences;
    }
    auto json_of = [](const eval::MatchAccuracy& accuracy) {
        return nlohmann::ordered_json{{"matches", accuracy.matches},
                                      {"correct", accuracy.correct},
                                      {"correspondences", accuracy.correspondences},
                                      {"precision", accuracy.precision()},
                                      {"recall", accuracy.recall()}};
    };
    return {{"tolerance_px", tolerance_.disparity},
            {"stereo", json_of(stereo)},
            {"trace", json_of(trace)}};
}

}  // namespace binofeat::sim
