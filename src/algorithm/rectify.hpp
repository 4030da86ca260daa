// Bit-accurate model of the FPGA's LUT-based stereo rectification block (epipolar rectification
// plus distortion removal). Plain C++; the calibration that produces the LUTs is in
// calibration.hpp. Format and arithmetic: docs/rectification.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "algorithm/image.hpp"

namespace binofeat {

// The rectification LUT of one camera: for each output pixel (row-major), the source coordinate
// in unsigned fixed point with `frac_bits` fraction bits (0..12). The source image has the same
// size as the output. A coordinate is outside when it is negative or beyond the last pixel
// centre (src_x > (width - 1) << frac_bits, likewise for y); such pixels come out 0.
struct RectifyMap {
    static constexpr int kMaxFracBits = 12;       // keeps the interpolation sum within 32 bits
    static constexpr std::int32_t kOutside = -1;  // the value quantisation uses for "outside"

    int width = 0;
    int height = 0;
    int frac_bits = 4;
    std::vector<std::int32_t> src_x;
    std::vector<std::int32_t> src_y;

    // Each output pixel reads the source pixel at the same position.
    static RectifyMap identity(int width, int height, int frac_bits = 4);
    // Quantises floating-point maps (as cv::initUndistortRectifyMap's CV_32FC1 output) with
    // round half up: q = floor(v * 2^frac_bits + 0.5). NaN or out-of-range values become kOutside.
    static RectifyMap from_float(int width, int height, const float* map_x, const float* map_y,
                                 int frac_bits = 4);

    bool is_identity() const;
    bool inside(std::size_t i) const;

    // Source rows that output row y reads, as [first, last]: floor(sy) of every inside pixel,
    // and floor(sy) + 1 where the y fraction is non-zero (a row of weight 0 is not read).
    // {0, -1} if the row reads nothing.
    std::pair<int, int> source_rows(int y) const;
    // Largest last - first + 1 over all output rows (0 if no row reads anything).
    int max_row_span() const;
    // Largest source_rows(y).second - y over rows that read something (may be negative): how
    // many rows past y must have arrived before output row y can be emitted.
    int max_lookahead() const;
};

// One output row of the bilinear remap, in integer arithmetic. With s = 2^frac_bits and the
// fractions fx, fy of the source coordinate:
//   top = p00 * (s - fx) + p01 * fx,  bottom = p10 * (s - fx) + p11 * fx,
//   out = (top * (s - fy) + bottom * fy + 2^(2 * frac_bits - 1)) >> (2 * frac_bits)
// i.e. rounded half up to 8 bits. Outside pixels are 0 (as Vitis Vision's remap). Reads only the
// rows source_rows(y) names. `out` holds map.width bytes. Throws std::invalid_argument if the
// source size differs from the map's.
void remap_row(const ImageU8& src, const RectifyMap& map, int y, std::uint8_t* out);

// The whole image, row by row through remap_row.
ImageU8 remap(const ImageU8& src, const RectifyMap& map);

}  // namespace binofeat
