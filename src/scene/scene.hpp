// Synthetic rectified stereo sequences with exact ground truth: the simulator's built-in default
// input and the reference for accuracy evaluation.
#pragma once

#include <cstdint>
#include <memory>

#include "algorithm/image.hpp"

namespace binofeat {

// Parameters of a synthetic sequence. Lengths are in scene units (metres), image quantities in
// pixels, intensities in grey levels. The degradations (blur, noise, brightness, JPEG) change
// only the rendered images, never the ground truth.
struct SceneParams {
    int width = 640, height = 480;  // pixels
    int frames = 10;
    double focal_px = 500;                                    // pixels
    double baseline = 0.12;                                   // scene units (metres)
    double motion_x = 0.02, motion_y = 0.0, motion_z = 0.05;  // per frame, metres
    double rotation_deg = 0.0;     // in-plane camera roll per frame, degrees
    double zoom = 1.0;             // focal-length factor per frame (1 = off)
    double blur_sigma = 0.0;       // Gaussian blur, pixels (0 = off)
    double noise_sigma = 0.0;      // additive Gaussian noise, grey levels (0 = off)
    double brightness_step = 0.0;  // added to all intensities per frame, grey levels
    int jpeg_quality = 0;          // 1..100 re-encodes through JPEG; 0 = off
    std::uint32_t seed = 1;
};

// One rendered frame. Pixel (x, y) has its centre at integer coordinates. Ground-truth planes have
// the size of the left image, or are empty when the frame was rendered without ground truth.
struct SceneFrame {
    ImageU8 left, right;
    // For each left pixel: xL - xR of the surface point seen there (>= 0); NaN where the point is
    // occluded in the right image or falls outside [0, width - 1].
    Plane<float> disparity;
    // For each left pixel: its position in the previous frame's left image; NaN for frame 0, where
    // the point is occluded there, or where it falls outside [0, width - 1] x [0, height - 1].
    Plane<float> prev_x, prev_y;
};

// Renders a rectified stereo rig (focal length focal_px, principal point at the image centre,
// right camera `baseline` to the right of the left one) looking at a far textured background and
// four nearer textured rectangles, all fronto-parallel, so disparity is piecewise constant. The
// layout is chosen so that at frame 0 the disparities span about 6..52 pixels at 640 wide whatever
// the focal length and baseline. The rig moves by (motion_x, motion_y, motion_z), rolls by
// rotation_deg and zooms by `zoom` per frame. Every pixel is ray-cast onto the nearest plane and
// the plane's texture sampled in the plane's own coordinates, so a surface point has the same
// intensity in every view and the ground truth is exact. Each texture is a raster of texels (two
// per texture unit, i.e. about two per pixel at frame 0) holding an analytic pattern, sampled
// bilinearly; texels are generated in tiles when first needed and cached (frame 0's in the
// constructor), so rendering costs a few milliseconds per 640x480 frame. The cache is shared by
// copies of a generator and guarded by a mutex: render() may be called from several threads.
class SceneGenerator {
  public:
    // Throws std::invalid_argument with a one-line message for impossible parameters, including
    // motion or zoom that would push the nearest plane above 128 px of disparity or move the
    // camera past it within the sequence.
    explicit SceneGenerator(const SceneParams& p);

    // Deterministic: the same parameters and frame give the same bytes, whatever was rendered
    // before. Without ground truth the disparity and prev planes are left empty, which saves
    // about half the time. Throws std::out_of_range unless 0 <= frame < frames.
    SceneFrame render(int frame, bool with_ground_truth = true) const;

    const SceneParams& params() const { return params_; }

    // The longest sequence, at most 1000000 frames, that the motion and zoom of `p` allow
    // (p.frames is ignored); 0 if not even frame 0 is possible.
    static int max_frames(const SceneParams& p);

  private:
    struct Impl;
    SceneParams params_;
    std::shared_ptr<Impl> impl_;
};

// Maps (x, y) through the 3x3 row-major homography H. Returns false, leaving ox and oy unchanged,
// if the point goes to infinity.
bool apply_homography(const double H[9], double x, double y, double& ox, double& oy);

}  // namespace binofeat
