// Internals of the scene generator shared by its files: the hashes every random choice derives
// from, the planes and cameras of the world, and the affine row functions and spans that ray
// casting and the ground truth are computed with.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "scene/scene.hpp"

namespace binofeat {
namespace scene_detail {

constexpr double kPi = 3.14159265358979323846;

inline std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

inline std::uint64_t hash(std::uint64_t a, std::int64_t b, std::int64_t c = 0, std::int64_t d = 0) {
    std::uint64_t h = mix(a);
    h = mix(h ^ static_cast<std::uint64_t>(b));
    h = mix(h ^ static_cast<std::uint64_t>(c));
    return mix(h ^ static_cast<std::uint64_t>(d));
}

// Uniform in [0, 1).
inline double unit(std::uint64_t h) {
    return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// A fronto-parallel plane Z = z in world coordinates; a rectangle unless `bounded` is false.
struct SurfacePlane {
    double z;
    bool bounded;
    double x0, x1, y0, y1;  // world extent of a rectangle
    double tex_scale;       // texture units per world unit
    double base_grey;
    std::uint64_t salt;
};

struct Camera {
    double cx, cy, cz;  // centre, world
    double c, s;        // cos and sin of the roll
    double f, px, py;   // focal length and principal point, pixels
};

// The background and four nearer rectangles, nearest first (layout.cpp). Depths are set from the
// disparity each plane has at frame 0 and the rectangles' extents from where they appear in the
// frame-0 image.
std::vector<SurfacePlane> make_layout(const SceneParams& p);

// Frame `frame`'s left camera, or its right one.
Camera make_camera(const SceneParams& p, int frame, bool right);
// Of make_camera(p, frame, ·): the focal length and the depth of the camera centre, which alone
// decide whether a frame can be rendered (SceneGenerator::max_frames).
double camera_focal(const SceneParams& p, int frame);
double camera_depth(const SceneParams& p, int frame);

// c0 + x * c1.
struct Affine {
    double c0, c1;
    double at(double x) const { return c0 + x * c1; }
};

struct Span {
    int begin = 0, end = 0;
};

inline Span intersect(Span a, Span b) {
    const int lo = std::max(a.begin, b.begin);
    return {lo, std::max(lo, std::min(a.end, b.end))};
}

// The first x in [0, n] with pred(x) true (n if none), for pred false...false true...true on
// [0, n). `guess` is where the answer probably is.
template <typename Pred>
int first_true(Pred pred, double guess, int n) {
    int lo = 0, hi = n;  // the answer lies in [lo, hi]
    int g;
    if (!(guess > 0)) {
        g = 0;
    } else if (guess >= n) {
        g = n;
    } else {
        g = static_cast<int>(std::ceil(guess));
    }
    if (g < n && pred(g)) {
        if (g == 0 || !pred(g - 1)) return g;
        hi = g - 1;
    } else if (g < n) {
        if (g + 1 >= n || pred(g + 1)) return g + 1;
        lo = g + 2;
    } else {
        if (n == 0 || !pred(n - 1)) return n;
        hi = n - 1;
    }
    while (lo < hi) {
        const int mid = lo + (hi - lo) / 2;
        if (pred(mid)) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    return lo;
}

// The integers x in [0, n) with lo <= f(x) < hi (<= hi if `closed`), where f(x) evaluates the
// affine function c0 + c1 x up to rounding, so that they form a span.
template <typename F>
Span solve(F f, double c0, double c1, double lo, double hi, bool closed, int n) {
    auto below = [&](double v) { return closed ? v <= hi : v < hi; };
    if (n <= 0) return {};
    if (!(c1 > 0) && !(c1 < 0)) {
        const double v = f(0);
        return v >= lo && below(v) ? Span{0, n} : Span{};
    }
    int begin, end;
    if (c1 > 0) {
        begin = first_true([&](int x) { return f(x) >= lo; }, (lo - c0) / c1, n);
        end = first_true([&](int x) { return !below(f(x)); }, (hi - c0) / c1, n);
    } else {
        begin = first_true([&](int x) { return below(f(x)); }, (hi - c0) / c1, n);
        end = first_true([&](int x) { return !(f(x) >= lo); }, (lo - c0) / c1, n);
    }
    return {begin, std::max(begin, end)};
}

inline Span solve(const Affine& a, double lo, double hi, bool closed, int n) {
    return solve([&](int x) { return a.at(x); }, a.c0, a.c1, lo, hi, closed, n);
}

// World X, Y where the ray through pixel (x, y) meets a plane: affine in (x, y), since the plane is
// fronto-parallel. `front` is false if the plane is not in front of the camera.
struct PlaneMap {
    bool front = false;
    double x00 = 0, xx = 0, xy = 0, y00 = 0, yx = 0, yy = 0;
    Affine row_x(int y) const { return {x00 + y * xy, xx}; }
    Affine row_y(int y) const { return {y00 + y * yy, yx}; }
};

// Where the rays of `cam` meet plane `pl` (layout.cpp).
PlaneMap plane_map(const Camera& cam, const SurfacePlane& pl);

}  // namespace scene_detail
}  // namespace binofeat
