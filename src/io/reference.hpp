// The reference chain of stages: rectify -> detect + describe -> record cap -> match. The
// reference tool runs it on files; the SoC tests run it on the same frames the model sees. Each
// stage's output is kept in FrameResult, so a mismatch against the model points at its stage.
#pragma once

#include <optional>
#include <vector>

#include "algorithm/feature.hpp"
#include "algorithm/image.hpp"
#include "algorithm/match.hpp"
#include "algorithm/rectify.hpp"
#include "io/io.hpp"

namespace binofeat {

struct FrameResult {
    int frame = 0;
    ImageU8 rect_left, rect_right;  // rectification stage output (kept when asked)
    ImageFeatures left, right;      // after the record cap
    std::vector<Match> stereo, trace;
};

class ReferenceChain {
  public:
    // Monocular when `binocular` is false: only the left camera, trace matching between
    // consecutive images. Maps absent mean the identity.
    ReferenceChain(int width, int height, const AlgoParams& params, bool binocular,
                   std::optional<RectifyMap> left_map = {},
                   std::optional<RectifyMap> right_map = {});

    // Processes the next frame; `right` is ignored when monocular.
    FrameResult process(const ImageU8& left, const ImageU8* right, bool keep_images = false);

    // Stage functions, usable on their own.
    ImageU8 rectify(const ImageU8& img, char camera) const;
    ImageFeatures extract_capped(const ImageU8& rectified, int frame, char camera) const;

  private:
    int width_, height_;
    AlgoParams params_;
    bool binocular_;
    std::optional<RectifyMap> left_map_, right_map_;
    std::optional<ImageFeatures> prev_left_;
    int frame_ = 0;
};

}  // namespace binofeat
