#include "io/reference.hpp"

#include "algorithm/extractor.hpp"
#include "io/algo_params.hpp"

namespace binofeat {

ReferenceChain::ReferenceChain(int width, int height, const AlgoParams& params, bool binocular,
                               std::optional<RectifyMap> left_map,
                               std::optional<RectifyMap> right_map)
    : width_(width),
      height_(height),
      params_(params),
      binocular_(binocular),
      left_map_(std::move(left_map)),
      right_map_(std::move(right_map)) {
    validate(params_, width_, height_);
}

ImageU8 ReferenceChain::rectify(const ImageU8& img, char camera) const {
    const auto& map = camera == 'R' ? right_map_ : left_map_;
    if (!map || map->is_identity()) return img;
    return remap(img, *map);
}

ImageFeatures ReferenceChain::extract_capped(const ImageU8& rectified, int frame,
                                             char camera) const {
    ImageFeatures out;
    out.frame = frame;
    out.camera = camera;
    out.features = extract(rectified, params_.extractor);
    out.dropped = apply_record_cap(out.features, params_.max_records);
    return out;
}

FrameResult ReferenceChain::process(const ImageU8& left, const ImageU8* right, bool keep_images) {
    auto check = [&](const ImageU8& img, const char* which) {
        if (img.width != width_ || img.height != height_) {
            throw InputError(std::string(which) + " image is " + std::to_string(img.width) + "x" +
                             std::to_string(img.height) + ", expected " + std::to_string(width_) +
                             "x" + std::to_string(height_));
        }
    };
    check(left, "left");
    FrameResult r;
    r.frame = frame_;
    ImageU8 rl = rectify(left, 'L');
    r.left = extract_capped(rl, frame_, 'L');
    if (binocular_) {
        if (right == nullptr) throw InputError("binocular frame without a right image");
        check(*right, "right");
        ImageU8 rr = rectify(*right, 'R');
        r.right = extract_capped(rr, frame_, 'R');
        r.stereo =
            match_all(r.left.features, r.right.features, MatchKind::Stereo, frame_, params_.match);
        if (keep_images) r.rect_right = std::move(rr);
    }
    if (prev_left_) {
        r.trace = match_all(r.left.features, prev_left_->features, MatchKind::Trace, frame_,
                            params_.match);
    }
    if (keep_images) r.rect_left = std::move(rl);
    prev_left_ = r.left;
    ++frame_;
    return r;
}

}  // namespace binofeat
