// Bit-accurate kernels of the feature extractor, in plain C++ with fixed-width integers. The
// streaming Extractor (extractor.hpp) and the tests call these; the SystemC feature extractor
// calls the Extractor.
#pragma once

#include <cstdint>

#include "algorithm/feature.hpp"
#include "algorithm/image.hpp"

namespace binofeat {

// Integral image of side (W+1)x(H+1) with a zero first row and column:
// I(x, y) = sum of img(i, j) for i < x, j < y, modulo 2^bits (the hardware word wraps; box sums
// stay exact while they fit in `bits`).
Plane<std::uint32_t> integral_image(const ImageU8& img, int bits);

inline std::uint32_t integral_mask(int bits) {
    return bits >= 32 ? 0xFFFFFFFFu : ((std::uint32_t{1} << bits) - 1u);
}

// Sum over the half-open box [x0, x1) x [y0, y1) of the image from two integral rows: `top` is
// integral row y0, `bottom` integral row y1. Exact modulo 2^bits.
inline std::uint32_t box_sum(const std::uint32_t* top, const std::uint32_t* bottom, int x0, int x1,
                             std::uint32_t mask) {
    return (bottom[x1] - bottom[x0] - top[x1] + top[x0]) & mask;
}

// One axis-aligned box of a filter: half-open offsets from the centre pixel.
struct Box {
    int x0, x1, y0, y1;
};

// Geometry of the three SURF box filters at one scale (SPEC.md, "Box filters").
struct HessianGeometry {
    int side = 0;  // L
    int lobe = 0;  // l = L / 3
    Box dxx_all;   // Dxx = all - 3 * middle (weights +1, -2, +1)
    Box dxx_mid;
    Box dyy_all;
    Box dyy_mid;
    Box dxy[4];  // weights +1, +1, -1, -1
    int area() const { return side * side; }
};

constexpr HessianGeometry hessian_geometry(int scale) {
    HessianGeometry g{};
    const int L = filter_side(scale);
    const int l = L / 3;
    const int c = (L - 1) / 2;
    const int o = (L - 2 * l - 1) / 2;
    g.side = L;
    g.lobe = l;
    g.dxx_all = {-c, c + 1, -(l - 1), l};
    g.dxx_mid = {-c + l, -c + 2 * l, -(l - 1), l};
    g.dyy_all = {-(l - 1), l, -c, c + 1};
    g.dyy_mid = {-(l - 1), l, -c + l, -c + 2 * l};
    const int a0 = -c + o, a1 = -c + o + l;
    const int b0 = -c + o + l + 1, b1 = -c + o + 2 * l + 1;
    g.dxy[0] = {a0, a1, a0, a1};  // +1: both on the negative side
    g.dxy[1] = {b0, b1, b0, b1};  // +1: both on the positive side
    g.dxy[2] = {b0, b1, a0, a1};  // -1
    g.dxy[3] = {a0, a1, b0, b1};  // -1
    return g;
}

// Raw (unnormalised) responses at one pixel, from the full integral image. The reference for
// tests; the Extractor computes the same sums row by row.
struct RawResponse {
    std::int32_t dxx, dyy, dxy;
};
RawResponse raw_response(const Plane<std::uint32_t>& integral, int x, int y,
                         const HessianGeometry& g, std::uint32_t mask);

// Fixed-point constants derived from a FixedPointFormat and omega.
struct FixedConstants {
    std::int64_t inv_area[kScales];  // round(2^inv_area_shift / L^2)
    int norm_shift = 0;              // inv_area_shift - response_frac_bits
    std::int64_t omega_q = 0;        // round(omega * 2^omega_frac_bits)
    int omega_shift = 0;
    std::int64_t threshold_q = 0;  // round(threshold * 2^(2 * response_frac_bits))
    int det_frac_bits = 0;
};
FixedConstants fixed_constants(const ExtractorParams& p);

// Rounded arithmetic shift right (round half up), as the hardware's adder-then-shift does.
[[gnu::always_inline]] inline std::int64_t round_shift(std::int64_t v, int shift) {
    return shift > 0 ? (v + (std::int64_t{1} << (shift - 1))) >> shift : v;
}

[[gnu::always_inline]] inline std::int64_t fixed_det(const RawResponse& r, int scale,
                                                     const FixedConstants& k) {
    const std::int64_t xx = round_shift(r.dxx * k.inv_area[scale], k.norm_shift);
    const std::int64_t yy = round_shift(r.dyy * k.inv_area[scale], k.norm_shift);
    const std::int64_t xy = round_shift(r.dxy * k.inv_area[scale], k.norm_shift);
    const std::int64_t wxy = round_shift(xy * k.omega_q, k.omega_shift);
    return xx * yy - wxy * wxy;
}

inline double float_det(const RawResponse& r, int scale, double omega) {
    const double inv = 1.0 / (filter_side(scale) * filter_side(scale));
    const double xx = r.dxx * inv, yy = r.dyy * inv, xy = omega * r.dxy * inv;
    return xx * yy - xy * xy;
}

// 9x9 box sum centred on (x, y): the averaging filter without its division.
inline std::uint32_t smooth_sum(const Plane<std::uint32_t>& integral, int x, int y,
                                std::uint32_t mask) {
    return box_sum(integral.row(y - kSmoothRadius), integral.row(y + kSmoothRadius + 1),
                   x - kSmoothRadius, x + kSmoothRadius + 1, mask);
}

}  // namespace binofeat
