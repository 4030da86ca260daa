// Stereo calibration files and the rectification LUTs derived from them (OpenCV). The LUT format
// and the kernel that applies it are in rectify.hpp; see docs/rectification.md.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "algorithm/rectify.hpp"

namespace binofeat {

// The rectification LUTs of a stereo pair: left and right camera, same output size.
struct StereoMaps {
    RectifyMap left;
    RectifyMap right;
};

// What load_stereo_maps accepts (docs/rectification.md gives the reasons).
struct CalibrationLimits {
    double singular = 1e-12;     // |det M| <= this x max|M_ij|^3: singular
    double camera_form = 1e-6;   // M's zeros and its 1 within this (M(1,0) relative to fy)
    double distortion = 1e3;     // |coefficient| at most
    double rotation = 1e-3;      // max|R^T R - I| and |det R - 1| at most
    double min_baseline = 1e-6;  // |T| at least, in the calibration's units
    double max_baseline = 1e6;   // |T| at most
    double min_in_view = 0.5;    // share of rectified pixels that map into the source, per camera
};
inline constexpr CalibrationLimits kCalibrationLimits{};

// Reads an OpenCV FileStorage file (YAML or XML) holding M1, D1, M2, D2 (camera matrices and
// distortion coefficients), R, T (right camera w.r.t. left) and optionally image_width and
// image_height (which, if present, must be positive and equal width and height). Validates them
// (kCalibrationLimits): every number finite; M1 and M2 non-singular camera matrices
// [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0 and the principal point on the image; distortion
// coefficients bounded; R a rotation; |T| neither zero nor huge. Runs cv::stereoRectify
// (CALIB_ZERO_DISPARITY, alpha 0) and cv::initUndistortRectifyMap (CV_32FC1) per camera at
// width x height, quantises the maps with RectifyMap::from_float, and requires each map to keep
// the image in view (at least min_in_view of its output pixels inside the source). Throws
// InputError (io.hpp) with one line naming the file and the field, e.g.
// "calibration 'c.yml': M1 is singular".
StereoMaps load_stereo_maps(const std::string& path, int width, int height, int frac_bits = 4);

// The same from the text of such a file (YAML, XML or JSON, told apart by its first bytes as
// OpenCV does); `name` stands for the file in messages.
StereoMaps stereo_maps_from_text(const std::string& text, const std::string& name, int width,
                                 int height, int frac_bits = 4);

// The share of a map's output pixels whose source coordinate is inside the image (0..1).
double in_view_share(const RectifyMap& map);

// Writes a calibration in the format load_stereo_maps reads (YAML or XML by the file extension).
// Throws InputError if the file cannot be written.
void save_stereo_calibration(const std::string& path, const cv::Mat& M1, const cv::Mat& D1,
                             const cv::Mat& M2, const cv::Mat& D2, const cv::Mat& R,
                             const cv::Mat& T, int width, int height);

}  // namespace binofeat
