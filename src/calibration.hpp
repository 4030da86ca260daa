// Stereo calibration files and the rectification LUTs derived from them (OpenCV). The LUT format
// and the kernel that applies it are in rectify.hpp; see docs/rectification.md.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "rectify.hpp"

namespace binofeat {

// The rectification LUTs of a stereo pair: left and right camera, same output size.
struct StereoMaps {
    RectifyMap left;
    RectifyMap right;
};

// Reads an OpenCV FileStorage file (YAML or XML) holding M1, D1, M2, D2 (camera matrices and
// distortion coefficients), R, T (right camera w.r.t. left) and optionally image_width and
// image_height (which, if present, must equal width and height). Runs cv::stereoRectify
// (CALIB_ZERO_DISPARITY, alpha 0) and cv::initUndistortRectifyMap (CV_32FC1) per camera at
// width x height and quantises the maps with RectifyMap::from_float. Throws std::runtime_error
// with a one-line message naming the file and the problem.
StereoMaps load_stereo_maps(const std::string& path, int width, int height, int frac_bits = 4);

// Writes a calibration in the format load_stereo_maps reads (YAML or XML by the file extension).
// Throws std::runtime_error if the file cannot be written.
void save_stereo_calibration(const std::string& path, const cv::Mat& M1, const cv::Mat& D1,
                             const cv::Mat& M2, const cv::Mat& D2, const cv::Mat& R,
                             const cv::Mat& T, int width, int height);

}  // namespace binofeat
