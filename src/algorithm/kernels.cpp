#include "algorithm/kernels.hpp"

#include <cmath>

namespace binofeat {

Plane<std::uint32_t> integral_image(const ImageU8& img, int bits) {
    const std::uint32_t mask = integral_mask(bits);
    Plane<std::uint32_t> out(img.width + 1, img.height + 1, 0u);
    for (int y = 0; y < img.height; ++y) {
        const std::uint8_t* src = img.row(y);
        const std::uint32_t* above = out.row(y);
        std::uint32_t* dst = out.row(y + 1);
        std::uint32_t run = 0;
        for (int x = 0; x < img.width; ++x) {
            run += src[x];
            dst[x + 1] = (above[x + 1] + run) & mask;
        }
    }
    return out;
}

namespace {
std::int32_t box_at(const Plane<std::uint32_t>& I, int x, int y, const Box& b, std::uint32_t mask) {
    return static_cast<std::int32_t>(
        box_sum(I.row(y + b.y0), I.row(y + b.y1), x + b.x0, x + b.x1, mask));
}
}  // namespace

RawResponse raw_response(const Plane<std::uint32_t>& I, int x, int y, const HessianGeometry& g,
                         std::uint32_t mask) {
    RawResponse r{};
    r.dxx = box_at(I, x, y, g.dxx_all, mask) - 3 * box_at(I, x, y, g.dxx_mid, mask);
    r.dyy = box_at(I, x, y, g.dyy_all, mask) - 3 * box_at(I, x, y, g.dyy_mid, mask);
    r.dxy = box_at(I, x, y, g.dxy[0], mask) + box_at(I, x, y, g.dxy[1], mask) -
            box_at(I, x, y, g.dxy[2], mask) - box_at(I, x, y, g.dxy[3], mask);
    return r;
}

FixedConstants fixed_constants(const ExtractorParams& p) {
    FixedConstants k;
    for (int s = 0; s < kScales; ++s) {
        const double area = filter_side(s) * filter_side(s);
        k.inv_area[s] = std::llround(std::ldexp(1.0, p.fx.inv_area_shift) / area);
    }
    k.norm_shift = p.fx.inv_area_shift - p.fx.response_frac_bits;
    k.omega_q = std::llround(std::ldexp(p.omega, p.fx.omega_frac_bits));
    k.omega_shift = p.fx.omega_frac_bits;
    k.det_frac_bits = 2 * p.fx.response_frac_bits;
    k.threshold_q = std::llround(std::ldexp(p.threshold, k.det_frac_bits));
    return k;
}

}  // namespace binofeat
