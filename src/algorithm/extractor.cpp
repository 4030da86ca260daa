#include "algorithm/extractor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "algorithm/kernels.hpp"

// Highway: det(H)'s products and the NMS's comparisons many pixels at a time, on the target the
// build is compiled for (AVX-512 in the native build). Highway 1.0.3 has no SSE2 target; for a
// generic x86-64 build it takes its portable EMU128 one, except with GCC before 12.3 (Debian's
// 12.2), where it marks EMU128 broken and takes the one-lane scalar target, on which det(H)
// keeps the compiler-vectorised loop. Every target gives the same bits.
#include <hwy/highway.h>

namespace binofeat {

namespace {

constexpr int kIntegralRows = kMaxFilterSide + 1;     // the 52-row integral window
constexpr int kDetMargin = (kMaxFilterSide - 1) / 2;  // det(H) exists 25 pixels from the edge

// det(H) of one row at one scale, for x in [x0, x1). Fixed and float differ only here.
struct FixedDet {
    using Value = std::int64_t;
    FixedConstants k;
    explicit FixedDet(const ExtractorParams& p) : k(fixed_constants(p)) {}
    Value threshold() const { return k.threshold_q; }
    double to_response(Value v) const {
        return std::ldexp(static_cast<double>(v), -k.det_frac_bits);
    }
    [[gnu::always_inline]] Value det(const RawResponse& r, int scale) const {
        return fixed_det(r, scale, k);
    }

    // fixed_det with the normalised responses narrowed to 32 bits, so that every product is a
    // 32 x 32 -> 64-bit multiply (the vector units have those; 64 x 64 is slower). The same
    // value wherever `narrow` holds: every intermediate then fits its narrower type.
    bool narrow = narrow_fits(k);
    [[gnu::always_inline]] Value det_narrow(const RawResponse& r, int scale) const {
        const auto inv = static_cast<std::int32_t>(k.inv_area[scale]);
        const auto norm = [&](std::int32_t v) __attribute__((always_inline)) {
            return static_cast<std::int32_t>(
                round_shift(static_cast<std::int64_t>(v) * inv, k.norm_shift));
        };
        const std::int32_t xx = norm(r.dxx), yy = norm(r.dyy), xy = norm(r.dxy);
        const auto wxy = static_cast<std::int32_t>(round_shift(
            static_cast<std::int64_t>(xy) * static_cast<std::int32_t>(k.omega_q), k.omega_shift));
        return static_cast<std::int64_t>(xx) * yy -
               static_cast<std::int64_t>(wxy) * static_cast<std::int64_t>(wxy);
    }

    static bool narrow_fits(const FixedConstants& k) {
        constexpr std::int64_t kMax32 = 0x7fffffff;
        // |Dxx|, |Dyy|, |Dxy| <= 2 * 255 * L^2 at any scale (each weight sum is at most 2 L^2).
        constexpr std::int64_t raw = 2 * 255 * kMaxFilterSide * kMaxFilterSide;
        if (k.omega_q < 0 || k.omega_q > kMax32 || k.norm_shift < 0 || k.norm_shift > 40 ||
            k.omega_shift < 0 || k.omega_shift > 40)
            return false;
        std::int64_t response = 0;
        for (int s = 0; s < kScales; ++s) {
            if (k.inv_area[s] < 0 || k.inv_area[s] > kMax32) return false;
            response = std::max(response, round_shift(raw * k.inv_area[s], k.norm_shift) + 1);
        }
        if (response > kMax32 || response > (std::int64_t{1} << 62) / (k.omega_q + 1)) return false;
        return round_shift(response * k.omega_q, k.omega_shift) + 1 <= kMax32;
    }
};

struct FloatDet {
    using Value = double;
    double omega, thr;
    explicit FloatDet(const ExtractorParams& p) : omega(p.omega), thr(p.threshold) {}
    Value threshold() const { return thr; }
    double to_response(Value v) const { return v; }
    Value det(const RawResponse& r, int scale) const { return float_det(r, scale, omega); }
    bool narrow = false;
    Value det_narrow(const RawResponse& r, int scale) const { return det(r, scale); }
};

}  // namespace

struct Extractor::Impl {
    virtual ~Impl() = default;
    virtual void push_row(const std::uint8_t* row, std::vector<Feature>& out) = 0;
};

namespace {

namespace hn = hwy::HWY_NAMESPACE;

// Kernels::Reference computes one pixel at a time, as written in kernels.hpp; Kernels::Vector
// computes rows: det(H) in loops the compiler vectorises, the NMS with Highway and BRIEF from
// fixed offsets. Both give the same bits (tests/test_algorithm.cpp compares them).
template <typename Policy, bool kVector>
class ExtractorImpl final : public Extractor::Impl {
    using Value = typename Policy::Value;

  public:
    ExtractorImpl(int w, int h, const ExtractorParams& p, const BriefPattern& pattern)
        : w_(w),
          h_(h),
          policy_(p),
          pattern_(pattern),
          mask_(integral_mask(p.fx.integral_bits)),
          // The integral's largest word is the sum of the whole image.
          wraps_(std::uint64_t{255} * static_cast<std::uint64_t>(w) *
                     static_cast<std::uint64_t>(h) >
                 mask_),
          // |Dxx|, |Dyy|, |Dxy| stay below 3 x 255 x L^2 (the largest filter's area): where that
          // fits the word's signed half, the strips give them exactly also from wrapped words.
          strips_exact_(!wraps_ || std::uint64_t{3} * 255 * hessian_geometry(kScales - 1).area() <
                                       (std::uint64_t{mask_} + 1) / 2),
          sign_shift_(32 - p.fx.integral_bits) {
        integral_.assign(static_cast<std::size_t>(kIntegralRows) * (w + 1), 0u);
        det_.assign(static_cast<std::size_t>(kScales) * 3 * w, Value{});
        smooth_.assign(static_cast<std::size_t>(kBriefWindow) * w, 0u);
        if (kVector) {
            flags_.assign(static_cast<std::size_t>(w), 0u);
            strips_.assign(3 * (static_cast<std::size_t>(w) + 1), 0u);
            smooth_.assign(static_cast<std::size_t>(2 * kBriefWindow) * w, 0u);
            for (int i = 0; i < kBriefPairs; ++i) {
                const BriefPair& q = pattern_[i];
                offsets_[i][0] = static_cast<std::ptrdiff_t>(q.y1) * w + q.x1;
                offsets_[i][1] = static_cast<std::ptrdiff_t>(q.y2) * w + q.x2;
            }
        }
        for (int s = 0; s < kScales; ++s) geom_[s] = hessian_geometry(s);
        reset();
    }

    void push_row(const std::uint8_t* row, std::vector<Feature>& out) override {
        const int y = rows_++;
        integrate(row, y);
        const int yd = y - kDetMargin;  // det row completed by integral row y + 1
        if (yd >= kDetMargin && yd < h_ - kDetMargin) {
            if (kVector) {
                compute_det_row_vector(yd);
            } else {
                compute_det_row(yd);
            }
        }
        const int yn = yd - 1;  // NMS row: det rows yn - 1 .. yn + 1 are present
        if (yn >= kBorder && yn < h_ - kBorder) {
            if (kVector) {
                suppress_vector(yn);
            } else {
                suppress(yn);
            }
        }
        const int ys = y - kSmoothRadius;  // smoothed row completed by integral row y + 1
        if (ys >= kSmoothRadius && ys < h_ - kSmoothRadius) {
            smooth_row(ys);
            if (kVector) mirror_smooth_row(ys);
        }
        const int yk = y - kDescribeReach;  // key points whose 49x49 window is now complete
        while (pending_head_ < pending_.size() && pending_[pending_head_].y == yk) {
            Feature f = pending_[pending_head_++];
            f.descriptor = kVector ? describe_vector(f.x, f.y) : describe(f.x, f.y);
            out.push_back(f);
        }
        if (rows_ == h_) reset();
    }

  private:
    void reset() {
        rows_ = 0;
        pending_.clear();
        pending_head_ = 0;
        std::fill(integral_.begin(), integral_.begin() + (w_ + 1), 0u);  // integral row 0
    }

    std::uint32_t* irow(int j) {
        return integral_.data() + static_cast<std::size_t>(j % kIntegralRows) * (w_ + 1);
    }
    Value* drow(int scale, int y) {
        return det_.data() + (static_cast<std::size_t>(scale) * 3 + y % 3) * w_;
    }
    std::uint16_t* srow(int y) {
        return smooth_.data() + static_cast<std::size_t>(y % kBriefWindow) * w_;
    }

    // Integrator: integral row y + 1 from integral row y and image row y.
    void integrate(const std::uint8_t* row, int y) {
        const std::uint32_t* above = irow(y);
        std::uint32_t* dst = irow(y + 1);
        dst[0] = 0;
        if (!kVector) {
            std::uint32_t run = 0;
            for (int x = 0; x < w_; ++x) {
                run += row[x];
                dst[x + 1] = (above[x + 1] + run) & mask_;
            }
            return;
        }
        // Vector: the row's running sum as four independent runs over its quarters (each add of
        // a run waits for the one before), then each quarter offset by the sums before it and
        // added to the row above, in loops the compiler vectorises. The same words: all of it is
        // modulo 2^32 before the mask.
        std::uint32_t* __restrict run = dst + 1;
        const int q = w_ / 4;
        std::uint32_t r[4] = {0, 0, 0, 0};
        for (int i = 0; i < q; ++i) {
            for (int k = 0; k < 4; ++k) run[k * q + i] = r[k] += row[k * q + i];
        }
        for (int i = 4 * q; i < w_; ++i) run[i] = r[3] += row[i];
        std::uint32_t offset = 0;
        for (int k = 0; k < 4; ++k) {
            const int end = k == 3 ? w_ : (k + 1) * q;
            for (int i = k * q; i < end; ++i) run[i] = (above[i + 1] + run[i] + offset) & mask_;
            offset += r[k];
        }
    }

    // A Hessian core: det(H) of row y at every scale.
    void compute_det_row(int y) {
        const int x0 = kDetMargin, x1 = w_ - kDetMargin;
        for (int s = 0; s < kScales; ++s) {
            const HessianGeometry& g = geom_[s];
            Value* out = drow(s, y);
            const std::uint32_t* xx_t = irow(y + g.dxx_all.y0);
            const std::uint32_t* xx_b = irow(y + g.dxx_all.y1);
            const std::uint32_t* yy_t = irow(y + g.dyy_all.y0);
            const std::uint32_t* yy_b = irow(y + g.dyy_all.y1);
            const std::uint32_t* yy_mt = irow(y + g.dyy_mid.y0);
            const std::uint32_t* yy_mb = irow(y + g.dyy_mid.y1);
            const std::uint32_t* a_t = irow(y + g.dxy[0].y0);
            const std::uint32_t* a_b = irow(y + g.dxy[0].y1);
            const std::uint32_t* b_t = irow(y + g.dxy[1].y0);
            const std::uint32_t* b_b = irow(y + g.dxy[1].y1);
            const Box& xa = g.dxy[0];
            const Box& xb = g.dxy[1];
            for (int x = x0; x < x1; ++x) {
                RawResponse r;
                r.dxx = static_cast<std::int32_t>(
                            box_sum(xx_t, xx_b, x + g.dxx_all.x0, x + g.dxx_all.x1, mask_)) -
                        3 * static_cast<std::int32_t>(
                                box_sum(xx_t, xx_b, x + g.dxx_mid.x0, x + g.dxx_mid.x1, mask_));
                r.dyy = static_cast<std::int32_t>(
                            box_sum(yy_t, yy_b, x + g.dyy_all.x0, x + g.dyy_all.x1, mask_)) -
                        3 * static_cast<std::int32_t>(
                                box_sum(yy_mt, yy_mb, x + g.dyy_mid.x0, x + g.dyy_mid.x1, mask_));
                // dxy[0] = (xa, ya), dxy[1] = (xb, yb), dxy[2] = (xb, ya), dxy[3] = (xa, yb)
                r.dxy = static_cast<std::int32_t>(box_sum(a_t, a_b, x + xa.x0, x + xa.x1, mask_)) +
                        static_cast<std::int32_t>(box_sum(b_t, b_b, x + xb.x0, x + xb.x1, mask_)) -
                        static_cast<std::int32_t>(box_sum(a_t, a_b, x + xb.x0, x + xb.x1, mask_)) -
                        static_cast<std::int32_t>(box_sum(b_t, b_b, x + xa.x0, x + xa.x1, mask_));
                out[x] = policy_.det(r, s);
            }
        }
    }

    // Non-maximum suppression over 3x3x3 and the threshold, at the scales with two neighbours.
    // A pixel that is a maximum at several scales keeps the one with the largest det(H).
    void suppress(int y) {
        const Value thr = policy_.threshold();
        for (int x = kBorder; x < w_ - kBorder; ++x) {
            int best_scale = -1;
            Value best{};
            for (int s = 1; s < kScales - 1; ++s) {
                const Value v = drow(s, y)[x];
                if (!(v > thr) || (best_scale >= 0 && !(v > best))) continue;
                if (is_local_max(v, s, x, y)) {
                    best_scale = s;
                    best = v;
                }
            }
            if (best_scale >= 0) flag(x, y, best_scale, best);
        }
    }

    // A key point into the flag FIFO: its strongest scale and det(H) there.
    void flag(int x, int y, int scale, Value det) {
        Feature f;
        f.x = x;
        f.y = y;
        f.scale = scale;
        f.response = policy_.to_response(det);
        pending_.push_back(f);
    }

    bool is_local_max(Value v, int s, int x, int y) {
        for (int ds = -1; ds <= 1; ++ds) {
            for (int dy = -1; dy <= 1; ++dy) {
                const Value* r = drow(s + ds, y + dy);
                for (int dx = -1; dx <= 1; ++dx) {
                    if ((ds | dy | dx) == 0) continue;
                    if (!(v > r[x + dx])) return false;
                }
            }
        }
        return true;
    }

    // compute_det_row as loops the compiler vectorises: the box sums a row at a time, and det(H)
    // with 32 x 32 -> 64-bit products where the format allows (FixedDet::det_narrow).
    void compute_det_row_vector(int y) {
        const int x0 = kDetMargin, x1 = w_ - kDetMargin;
        const std::uint32_t mask = mask_;
        for (int s = 0; s < kScales; ++s) {
            const HessianGeometry& g = geom_[s];
            const std::uint32_t* __restrict xx_t = irow(y + g.dxx_all.y0);
            const std::uint32_t* __restrict xx_b = irow(y + g.dxx_all.y1);
            const std::uint32_t* __restrict yy_t = irow(y + g.dyy_all.y0);
            const std::uint32_t* __restrict yy_b = irow(y + g.dyy_all.y1);
            const std::uint32_t* __restrict ym_t = irow(y + g.dyy_mid.y0);
            const std::uint32_t* __restrict ym_b = irow(y + g.dyy_mid.y1);
            const std::uint32_t* __restrict a_t = irow(y + g.dxy[0].y0);
            const std::uint32_t* __restrict a_b = irow(y + g.dxy[0].y1);
            const std::uint32_t* __restrict b_t = irow(y + g.dxy[1].y0);
            const std::uint32_t* __restrict b_b = irow(y + g.dxy[1].y1);
            const int xa0 = g.dxx_all.x0, xa1 = g.dxx_all.x1;
            const int xm0 = g.dxx_mid.x0, xm1 = g.dxx_mid.x1;
            const int ya0 = g.dyy_all.x0, ya1 = g.dyy_all.x1;
            const int ym0 = g.dyy_mid.x0, ym1 = g.dyy_mid.x1;
            const int pa0 = g.dxy[0].x0, pa1 = g.dxy[0].x1;
            const int pb0 = g.dxy[1].x0, pb1 = g.dxy[1].x1;
            Value* __restrict out = drow(s, y);
            int x = x0;
#if HWY_TARGET != HWY_SCALAR  // the vector det(H) needs two 32-bit lanes to a 64-bit one
            if constexpr (std::is_same_v<Policy, FixedDet>) {
                if (policy_.narrow) {
                    const Rows rows{xx_t, xx_b, yy_t, yy_b, ym_t, ym_b, a_t, a_b, b_t, b_b};
                    const Columns cols{xa0, xa1, xm0, xm1, ya0, ya1, ym0, ym1, pa0, pa1, pb0, pb1};
                    x = strips_exact_ ? det_row_unwrapped(s, y, x0, x1, out)
                                      : det_row_narrow(rows, cols, s, x0, x1, out);
                }
            }
#endif
            // The lambdas are always inlined, also in the unoptimised (sanitized) build, where
            // calls per box sum made this loop the run's slowest part.
            const auto row = [&](auto det) __attribute__((always_inline)) {
                for (; x < x1; ++x) {
                    const auto box = [&](const std::uint32_t* t, const std::uint32_t* b, int b0,
                                         int b1) __attribute__((always_inline)) {
                        return static_cast<std::int32_t>(
                            (b[x + b1] - b[x + b0] - t[x + b1] + t[x + b0]) & mask);
                    };
                    RawResponse r;
                    r.dxx = box(xx_t, xx_b, xa0, xa1) - 3 * box(xx_t, xx_b, xm0, xm1);
                    r.dyy = box(yy_t, yy_b, ya0, ya1) - 3 * box(ym_t, ym_b, ym0, ym1);
                    // dxy[0] = (xa, ya), dxy[1] = (xb, yb), dxy[2] = (xb, ya), dxy[3] = (xa, yb)
                    r.dxy = box(a_t, a_b, pa0, pa1) + box(b_t, b_b, pb0, pb1) -
                            box(a_t, a_b, pb0, pb1) - box(b_t, b_b, pa0, pa1);
                    out[x] = det(r);
                }
            };
            if (policy_.narrow) {
                row([&](const RawResponse& r)
                        __attribute__((always_inline)) { return policy_.det_narrow(r, s); });
            } else {
                row([&](const RawResponse& r)
                        __attribute__((always_inline)) { return policy_.det(r, s); });
            }
        }
    }

#if HWY_TARGET != HWY_SCALAR
    // The integral rows and column offsets of one scale's boxes, as compute_det_row_vector
    // names them.
    struct Rows {
        const std::uint32_t *xx_t, *xx_b, *yy_t, *yy_b, *ym_t, *ym_b, *a_t, *a_b, *b_t, *b_b;
    };
    struct Columns {
        int xa0, xa1, xm0, xm1, ya0, ya1, ym0, ym1, pa0, pa1, pb0, pb1;
    };

    using D32 = hn::ScalableTag<std::int32_t>;
    using V32 = hn::Vec<D32>;

    // det(H) in the narrow format (FixedDet::det_narrow) of a vector of pixels from their Dxx,
    // Dyy and Dxy, stored at `out`: each half of the vector is widened to 64-bit lanes, in which
    // every product is 32 x 32 -> 64 (MulEven of the low halves; the compiler makes 64 x 64
    // multiplies of the scalar code).
    class NarrowDet {
      public:
        NarrowDet(const FixedConstants& k, int s)
            : inv_(hn::Set(d32_, static_cast<std::int32_t>(k.inv_area[s]))),
              omega_(hn::Set(d32_, static_cast<std::int32_t>(k.omega_q))),
              half_n_(hn::Set(d64_, k.norm_shift > 0 ? std::int64_t{1} << (k.norm_shift - 1) : 0)),
              half_o_(
                  hn::Set(d64_, k.omega_shift > 0 ? std::int64_t{1} << (k.omega_shift - 1) : 0)),
              ns_(k.norm_shift),
              os_(k.omega_shift) {}
        void operator()(V32 dxx, V32 dyy, V32 dxy, Value* out) const {
            const hn::Half<D32> dh;
            const auto lower = [&](V32 v) { return hn::PromoteTo(d64_, hn::LowerHalf(dh, v)); };
            const auto upper = [&](V32 v) { return hn::PromoteTo(d64_, hn::UpperHalf(dh, v)); };
            hn::StoreU(det(lower(dxx), lower(dyy), lower(dxy)), d64_, out);
            hn::StoreU(det(upper(dxx), upper(dyy), upper(dxy)), d64_, out + hn::Lanes(d64_));
        }

      private:
        using D64 = hn::Repartition<std::int64_t, D32>;
        using V64 = hn::Vec<D64>;
        // round_shift (a shift by 0 adds 0). 64-bit lanes that hold a 32-bit value are its sign
        // extension, so their low halves are the value for the next MulEven.
        static V64 shift(V64 v, V64 half, int bits) {
            return hn::ShiftRightSame(hn::Add(v, half), bits);
        }
        V64 mul(V64 a, V32 b) const { return hn::MulEven(hn::BitCast(d32_, a), b); }
        V64 det(V64 xx, V64 yy, V64 xy) const {
            const V64 nxx = shift(mul(xx, inv_), half_n_, ns_);
            const V64 nyy = shift(mul(yy, inv_), half_n_, ns_);
            const V64 nxy = shift(mul(xy, inv_), half_n_, ns_);
            const V64 wxy = shift(mul(nxy, omega_), half_o_, os_);
            return hn::Sub(mul(nxx, hn::BitCast(d32_, nyy)), mul(wxy, hn::BitCast(d32_, wxy)));
        }
        D32 d32_;
        D64 d64_;
        V32 inv_, omega_;
        V64 half_n_, half_o_;
        int ns_, os_;
    };

    // The narrow det(H) of row pixels [x0, x1) at scale s with Highway, a vector of pixels at a
    // time, each box sum masked to the integral word. Returns the first pixel it left to the
    // caller.
    int det_row_narrow(const Rows& r, const Columns& c, int s, int x0, int x1, Value* out) const {
        const D32 d32;
        const hn::RebindToUnsigned<D32> du;
        const int n = static_cast<int>(hn::Lanes(d32));
        const auto mask = hn::Set(du, mask_);
        const auto box = [&](const std::uint32_t* t, const std::uint32_t* b, int b0, int b1,
                             int x) {
            const auto v = hn::Add(hn::Sub(hn::LoadU(du, b + x + b1), hn::LoadU(du, b + x + b0)),
                                   hn::Sub(hn::LoadU(du, t + x + b0), hn::LoadU(du, t + x + b1)));
            return hn::BitCast(d32, hn::And(v, mask));
        };
        const auto minus_three = [](V32 a, V32 m) { return hn::Sub(a, hn::Add(m, hn::Add(m, m))); };
        const NarrowDet det(policy_.k, s);
        int x = x0;
        for (; x + n <= x1; x += n) {
            const V32 dxx = minus_three(box(r.xx_t, r.xx_b, c.xa0, c.xa1, x),
                                        box(r.xx_t, r.xx_b, c.xm0, c.xm1, x));
            const V32 dyy = minus_three(box(r.yy_t, r.yy_b, c.ya0, c.ya1, x),
                                        box(r.ym_t, r.ym_b, c.ym0, c.ym1, x));
            const V32 dxy = hn::Sub(
                hn::Add(box(r.a_t, r.a_b, c.pa0, c.pa1, x), box(r.b_t, r.b_b, c.pb0, c.pb1, x)),
                hn::Add(box(r.a_t, r.a_b, c.pb0, c.pb1, x), box(r.b_t, r.b_b, c.pa0, c.pa1, x)));
            det(dxx, dyy, dxy, out + x);
        }
        return x;
    }

    // The narrow det(H) of row y at scale S (strips_exact_). Where the integral cannot wrap
    // (!wraps_) every box sum is its true value, so the sums may be regrouped: the boxes of each
    // filter that share rows are read from those rows' difference (a strip: the columns' sums
    // over the rows), formed once per column. Dxx is then one strip at four columns, Dyy the
    // strip (all - 3 x middle rows) at two and Dxy the strip (rows a - rows b) at four. The
    // geometry is a constant, so the columns are immediate offsets. Where the words wrap (held
    // modulo 2^B, B = algo.integral_bits), each box sum the reference masks to B bits is its true
    // value (B >= 21 holds the largest box), so its Dxx, Dyy, Dxy are the true ones; the
    // regrouped sums equal them modulo 2^B, and the true value fits B bits signed
    // (strips_exact_): extending the sign from bit B - 1 gives it. Returns the first pixel it
    // left to the caller: x1, or x0 for a row narrower than a vector.
    template <int S>
    int det_row_unwrapped(int y, int x0, int x1, Value* out) {
        constexpr HessianGeometry g = hessian_geometry(S);
        static_assert(g.dyy_all.x0 == g.dyy_mid.x0 && g.dyy_all.x1 == g.dyy_mid.x1);
        static_assert(g.dxx_all.y0 == g.dxx_mid.y0 && g.dxx_all.y1 == g.dxx_mid.y1);
        static_assert(g.dxy[2].x0 == g.dxy[1].x0 && g.dxy[3].x0 == g.dxy[0].x0);
        static_assert(g.dxy[2].y0 == g.dxy[0].y0 && g.dxy[3].y0 == g.dxy[1].y0);
        constexpr int c = (g.side - 1) / 2;  // the columns used: x - c .. x + c + 1
        const D32 d32;
        const hn::RebindToUnsigned<D32> du;
        const int n = static_cast<int>(hn::Lanes(d32));
        if (x1 - x0 < n) return x0;
        const std::size_t stride = static_cast<std::size_t>(w_) + 1;
        std::uint32_t* __restrict sxx = strips_.data();
        std::uint32_t* __restrict syy = sxx + stride;
        std::uint32_t* __restrict sxy = syy + stride;
        const int lo = x0 - c, hi = x1 + c + 1;
        {
            const std::uint32_t* __restrict t = irow(y + g.dxx_all.y0);
            const std::uint32_t* __restrict b = irow(y + g.dxx_all.y1);
            for (int i = lo; i < hi; ++i) sxx[i] = b[i] - t[i];
        }
        {
            const std::uint32_t* __restrict at = irow(y + g.dyy_all.y0);
            const std::uint32_t* __restrict ab = irow(y + g.dyy_all.y1);
            const std::uint32_t* __restrict mt = irow(y + g.dyy_mid.y0);
            const std::uint32_t* __restrict mb = irow(y + g.dyy_mid.y1);
            for (int i = lo; i < hi; ++i) syy[i] = (ab[i] - at[i]) - 3u * (mb[i] - mt[i]);
        }
        {
            const std::uint32_t* __restrict at = irow(y + g.dxy[0].y0);
            const std::uint32_t* __restrict ab = irow(y + g.dxy[0].y1);
            const std::uint32_t* __restrict bt = irow(y + g.dxy[1].y0);
            const std::uint32_t* __restrict bb = irow(y + g.dxy[1].y1);
            for (int i = lo; i < hi; ++i) sxy[i] = (ab[i] - at[i]) - (bb[i] - bt[i]);
        }
        const auto at = [&](const std::uint32_t* strip, int column, int x) {
            return hn::BitCast(d32, hn::LoadU(du, strip + x + column));
        };
        const NarrowDet det(policy_.k, S);
        const int sh = sign_shift_;
        const auto exact = [&](V32 v) { return hn::ShiftRightSame(hn::ShiftLeftSame(v, sh), sh); };
        for (int x = x0;; x = std::min(x + n, x1 - n)) {  // the last vector may overlap
            const V32 mid = hn::Sub(at(sxx, g.dxx_mid.x1, x), at(sxx, g.dxx_mid.x0, x));
            V32 dxx = hn::Sub(hn::Sub(at(sxx, g.dxx_all.x1, x), at(sxx, g.dxx_all.x0, x)),
                              hn::Add(mid, hn::Add(mid, mid)));
            V32 dyy = hn::Sub(at(syy, g.dyy_all.x1, x), at(syy, g.dyy_all.x0, x));
            V32 dxy = hn::Add(hn::Sub(at(sxy, g.dxy[0].x1, x), at(sxy, g.dxy[0].x0, x)),
                              hn::Sub(at(sxy, g.dxy[1].x0, x), at(sxy, g.dxy[1].x1, x)));
            if (wraps_) {
                dxx = exact(dxx);
                dyy = exact(dyy);
                dxy = exact(dxy);
            }
            det(dxx, dyy, dxy, out + x);
            if (x == x1 - n) break;
        }
        return x1;
    }
    using UnwrappedRow = int (ExtractorImpl::*)(int, int, int, Value*);
    template <std::size_t... S>
    static constexpr std::array<UnwrappedRow, kScales> unwrapped_rows(std::index_sequence<S...>) {
        return {&ExtractorImpl::det_row_unwrapped<static_cast<int>(S)>...};
    }
    int det_row_unwrapped(int s, int y, int x0, int x1, Value* out) {
        static constexpr auto rows = unwrapped_rows(std::make_index_sequence<kScales>());
        return (this->*rows[static_cast<std::size_t>(s)])(y, x0, x1, out);
    }

#endif  // HWY_TARGET != HWY_SCALAR

    // suppress with whole rows: a block of pixels at a time is tested against the threshold and
    // then, while any lane is left, against its 26 neighbours; the pixels that remain are flagged
    // by scale, and the flags resolved in raster order as suppress() does.
    void suppress_vector(int y) {
        using D = hn::ScalableTag<Value>;
        const D d;
        const int lanes = static_cast<int>(hn::Lanes(d));
        const int x_begin = kBorder, x_end = w_ - kBorder;
        const auto thr = hn::Set(d, policy_.threshold());
        bool any = false;
        const Value* rows[kScales][3];
        for (int s = 0; s < kScales; ++s) {
            for (int dy = -1; dy <= 1; ++dy) rows[s][dy + 1] = drow(s, y + dy);
        }
        int x = x_begin;
        for (; x + lanes <= x_end; x += lanes) {
            // The threshold at every scale first: most blocks end here.
            auto above = hn::Gt(hn::LoadU(d, rows[1][1] + x), thr);
            for (int s = 2; s < kScales - 1; ++s) {
                above = hn::Or(above, hn::Gt(hn::LoadU(d, rows[s][1] + x), thr));
            }
            if (hn::AllFalse(d, above)) continue;
            // Then, at every scale without a branch, the threshold and the pixel's two
            // neighbours in its own row; only the scales where a lane is left go on.
            using M = decltype(hn::Gt(thr, thr));
            M first[kScales];
            unsigned live = 0;
            for (int s = 1; s < kScales - 1; ++s) {
                const Value* centre = rows[s][1] + x;
                const auto v = hn::LoadU(d, centre);
                first[s] = hn::And(hn::Gt(v, thr), hn::And(hn::Gt(v, hn::LoadU(d, centre - 1)),
                                                           hn::Gt(v, hn::LoadU(d, centre + 1))));
                live |= static_cast<unsigned>(!hn::AllFalse(d, first[s])) << s;
            }
            for (; live != 0; live &= live - 1) {
                const int s = __builtin_ctz(live);
                const auto v = hn::LoadU(d, rows[s][1] + x);
                // The other neighbours, likeliest to be larger first: the rows above and below,
                // then the scales below and above.
                const auto beats = [&](const Value* r) {
                    return hn::And(
                        hn::Gt(v, hn::LoadU(d, r)),
                        hn::And(hn::Gt(v, hn::LoadU(d, r - 1)), hn::Gt(v, hn::LoadU(d, r + 1))));
                };
                auto m = hn::And(first[s], hn::And(beats(rows[s][0] + x), beats(rows[s][2] + x)));
                if (hn::AllFalse(d, m)) continue;
                m = hn::And(m, hn::And(beats(rows[s - 1][1] + x), beats(rows[s + 1][1] + x)));
                if (hn::AllFalse(d, m)) continue;
                m = hn::And(m,
                            hn::And(hn::And(beats(rows[s - 1][0] + x), beats(rows[s - 1][2] + x)),
                                    hn::And(beats(rows[s + 1][0] + x), beats(rows[s + 1][2] + x))));
                if (hn::AllFalse(d, m)) continue;
                std::uint8_t bytes[8] = {};
                hn::StoreMaskBits(d, m, bytes);
                std::uint64_t bits = 0;
                std::memcpy(&bits, bytes, sizeof bits);
                for (; bits != 0; bits &= bits - 1) {
                    flags_[static_cast<std::size_t>(x + __builtin_ctzll(bits))] |=
                        std::uint8_t(1u << s);
                }
                any = true;
            }
        }
        for (; x < x_end; ++x) {
            for (int s = 1; s < kScales - 1; ++s) {
                const Value v = rows[s][1][x];
                if (v > policy_.threshold() && is_local_max(v, s, x, y)) {
                    flags_[static_cast<std::size_t>(x)] |= std::uint8_t(1u << s);
                    any = true;
                }
            }
        }
        if (!any) return;
        for (int x = x_begin; x < x_end; ++x) {
            if ((x - x_begin) % 8 == 0 && x + 8 <= x_end) {  // skip eight clear pixels at once
                std::uint64_t word = 0;
                std::memcpy(&word, &flags_[static_cast<std::size_t>(x)], sizeof word);
                if (word == 0) {
                    x += 7;
                    continue;
                }
            }
            const unsigned flags = flags_[static_cast<std::size_t>(x)];
            if (flags == 0) continue;
            flags_[static_cast<std::size_t>(x)] = 0;
            int best_scale = -1;
            Value best{};
            for (int s = 1; s < kScales - 1; ++s) {
                if (!((flags >> s) & 1u)) continue;
                const Value v = drow(s, y)[x];
                if (best_scale < 0 || v > best) {
                    best_scale = s;
                    best = v;
                }
            }
            flag(x, y, best_scale, best);
        }
    }

    // Averaging filter: the 9x9 box sum of row y.
    void smooth_row(int y) {
        const std::uint32_t* top = irow(y - kSmoothRadius);
        const std::uint32_t* bottom = irow(y + kSmoothRadius + 1);
        std::uint16_t* out = srow(y);
        for (int x = kSmoothRadius; x < w_ - kSmoothRadius; ++x) {
            out[x] = static_cast<std::uint16_t>(
                box_sum(top, bottom, x - kSmoothRadius, x + kSmoothRadius + 1, mask_));
        }
    }

    // The 128 compare modules on the 49x49 window of smoothed values.
    Descriptor describe(int x, int y) {
        Descriptor d;
        for (int i = 0; i < kBriefPairs; ++i) {
            const BriefPair& p = pattern_[i];
            if (srow(y + p.y1)[x + p.x1] > srow(y + p.y2)[x + p.x2]) d.set_bit(i);
        }
        return d;
    }

    // Vector: smoothed row y also sits in slot y % N + N of the ring, so the N rows of a window
    // are contiguous whatever row the ring starts at, and each pair is two fixed offsets.
    void mirror_smooth_row(int y) {
        std::uint16_t* row = srow(y);
        std::copy(row, row + w_, row + static_cast<std::size_t>(kBriefWindow) * w_);
    }

    Descriptor describe_vector(int x, int y) {
        const std::size_t first = static_cast<std::size_t>((y - kBriefRadius) % kBriefWindow);
        const std::uint16_t* centre =
            smooth_.data() + (first + kBriefRadius) * static_cast<std::size_t>(w_) + x;
        std::uint64_t half[2] = {0, 0};
        for (int h = 0; h < 2; ++h) {
            std::uint64_t bits = 0;
            for (int i = 64 * h; i < 64 * h + 64; ++i) {
                bits = (bits << 1) | (centre[offsets_[i][0]] > centre[offsets_[i][1]] ? 1u : 0u);
            }
            half[h] = bits;
        }
        Descriptor d;
        d.hi = half[0];
        d.lo = half[1];
        return d;
    }

    int w_, h_;
    Policy policy_;
    BriefPattern pattern_;
    std::uint32_t mask_;
    bool wraps_;         // whether an integral word can wrap (else its mask is the identity)
    bool strips_exact_;  // det_row_unwrapped gives the reference's det(H), wrapping or not
    int sign_shift_;     // 32 - algo.integral_bits
    HessianGeometry geom_[kScales];
    std::vector<std::uint32_t> integral_;
    std::vector<Value> det_;
    std::vector<std::uint32_t> strips_;  // Vector, unwrapped: Dxx, Dyy and Dxy's strips of a row
    std::vector<std::uint16_t> smooth_;
    std::vector<std::uint8_t> flags_;  // Vector: bit s set where scale s is a local maximum
    std::ptrdiff_t offsets_[kBriefPairs][2] = {};  // Vector: each pair's two samples
    std::vector<Feature> pending_;                 // the key-point flag FIFO
    std::size_t pending_head_ = 0;
    int rows_ = 0;
};

}  // namespace

namespace {
template <bool kVector>
std::unique_ptr<Extractor::Impl> make_impl(int width, int height, const ExtractorParams& params,
                                           const BriefPattern& pattern) {
    if (params.datapath == Datapath::Fixed) {
        return std::make_unique<ExtractorImpl<FixedDet, kVector>>(width, height, params, pattern);
    }
    return std::make_unique<ExtractorImpl<FloatDet, kVector>>(width, height, params, pattern);
}
}  // namespace

Extractor::Extractor(int width, int height, const ExtractorParams& params,
                     const BriefPattern& pattern, Kernels kernels)
    : width_(width), height_(height) {
    impl_ = kernels == Kernels::Vector ? make_impl<true>(width, height, params, pattern)
                                       : make_impl<false>(width, height, params, pattern);
}

Extractor::~Extractor() = default;

void Extractor::push_row(const std::uint8_t* row, std::vector<Feature>& out) {
    impl_->push_row(row, out);
}

std::vector<Feature> extract(const ImageU8& img, const ExtractorParams& params,
                             const BriefPattern& pattern, Extractor::Kernels kernels) {
    Extractor ex(img.width, img.height, params, pattern, kernels);
    std::vector<Feature> out;
    for (int y = 0; y < img.height; ++y) ex.push_row(img.row(y), out);
    return out;
}

Descriptor describe_direct(const ImageU8& img, int x, int y, const BriefPattern& pattern) {
    auto sample = [&](int sx, int sy) {
        std::uint32_t sum = 0;
        for (int j = -kSmoothRadius; j <= kSmoothRadius; ++j) {
            for (int i = -kSmoothRadius; i <= kSmoothRadius; ++i) sum += img.at(sx + i, sy + j);
        }
        return sum;
    };
    Descriptor d;
    for (int i = 0; i < kBriefPairs; ++i) {
        const BriefPair& p = pattern[i];
        if (sample(x + p.x1, y + p.y1) > sample(x + p.x2, y + p.y2)) d.set_bit(i);
    }
    return d;
}

std::size_t apply_record_cap(std::vector<Feature>& features, int capacity) {
    const std::size_t cap = static_cast<std::size_t>(std::max(capacity, 0));
    if (features.size() <= cap) return 0;
    const std::size_t dropped = features.size() - cap;
    features.resize(cap);
    return dropped;
}

}  // namespace binofeat
