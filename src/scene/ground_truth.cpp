// The left view's ground truth, computed run by run as the view is rendered: the disparity of
// each pixel where the right camera sees the same point, and its position in the previous frame
// where that frame's left camera sees it.
#include <algorithm>
#include <limits>
#include <vector>

#include "scene/geometry.hpp"
#include "scene/scene_impl.hpp"

namespace binofeat {
namespace scene_detail {
namespace {

// Calls fn(a, b) for each run of [s.begin, s.end) that no span of `cover` covers.
template <typename Fn>
void for_uncovered(Span s, std::vector<Span>& cover, Fn fn) {
    std::sort(cover.begin(), cover.end(), [](Span a, Span b) { return a.begin < b.begin; });
    int x = s.begin;
    for (const Span& c : cover) {
        if (c.begin >= c.end || c.end <= x) continue;
        if (c.begin >= s.end) break;
        if (c.begin > x) fn(x, c.begin);
        x = c.end;
    }
    if (x < s.end) fn(x, s.end);
}

}  // namespace

// Ground truth of the left pixels [b, e) of row y, which all see plane i. A point P on plane i
// seen by another camera is occluded there iff that camera's ray to P crosses a nearer rectangle
// first; both that ray's crossing and P's projection are affine along the row, so the visible
// pixels are spans.
void segment_truth(const std::vector<SurfacePlane>& planes, const PlaneMap& map, int i, int y,
                   int b, int e, GroundTruth& gt, std::vector<Span>& cover) {
    const SurfacePlane& pl = planes[i];
    const int w = gt.disparity->width, h = gt.disparity->height;
    const Affine X = map.row_x(y), Y = map.row_y(y);
    // Same depth for both cameras of the rectified rig, so the shift is f * B / depth; the right
    // camera's ray through (x - d, y) reaches P. The rays are evaluated exactly as render_view
    // evaluates them, so that where x - d is a whole pixel the two agree even at an edge.
    const double d = gt.left->f * gt.baseline / (pl.z - gt.left->cz);
    const double inf = std::numeric_limits<double>::infinity();
    const Span s =
        intersect({b, e}, solve([&](int x) { return x - d; }, -d, 1.0, 0.0, inf, false, w));
    cover.clear();
    for (int j = 0; j < i; ++j) {
        if (!planes[j].bounded || !gt.right[j].front) continue;
        const Affine rx = gt.right[j].row_x(y), ry = gt.right[j].row_y(y);
        const SurfacePlane& q = planes[j];
        const Span sx = solve([&](int x) { return rx.at(x - d); }, rx.c0 - d * rx.c1, rx.c1, q.x0,
                              q.x1, false, w);
        const Span sy = solve([&](int x) { return ry.at(x - d); }, ry.c0 - d * ry.c1, ry.c1, q.y0,
                              q.y1, false, w);
        cover.push_back(intersect(s, intersect(sx, sy)));
    }
    float* disparity = gt.disparity->row(y);
    const auto df = static_cast<float>(d);
    for_uncovered(s, cover, [&](int a, int z) { std::fill(disparity + a, disparity + z, df); });

    if (!gt.prev) return;
    const Camera& pc = *gt.prev;
    const double dz = pl.z - pc.cz;
    if (!(dz > 0)) return;
    const double k = pc.f / dz;
    const Affine ex{X.c0 - pc.cx, X.c1}, ey{Y.c0 - pc.cy, Y.c1};
    const Affine u{pc.px + k * (pc.c * ex.c0 + pc.s * ey.c0), k * (pc.c * ex.c1 + pc.s * ey.c1)};
    const Affine v{pc.py + k * (-pc.s * ex.c0 + pc.c * ey.c0), k * (-pc.s * ex.c1 + pc.c * ey.c1)};
    const Span t = intersect(intersect({b, e}, solve(u, 0.0, w - 1.0, true, w)),
                             solve(v, 0.0, h - 1.0, true, w));
    cover.clear();
    for (int j = 0; j < i; ++j) {
        const PlaneMap& q = gt.prev_maps[j];
        if (!planes[j].bounded || !q.front) continue;
        // As PlaneMap::row_x(v).at(u): the previous frame's render at whole pixels (u, v).
        const Span sx = solve([&](int x) { return (q.x00 + v.at(x) * q.xy) + u.at(x) * q.xx; },
                              q.x00 + u.c0 * q.xx + v.c0 * q.xy, u.c1 * q.xx + v.c1 * q.xy,
                              planes[j].x0, planes[j].x1, false, w);
        const Span sy = solve([&](int x) { return (q.y00 + v.at(x) * q.yy) + u.at(x) * q.yx; },
                              q.y00 + u.c0 * q.yx + v.c0 * q.yy, u.c1 * q.yx + v.c1 * q.yy,
                              planes[j].y0, planes[j].y1, false, w);
        cover.push_back(intersect(t, intersect(sx, sy)));
    }
    float* prev_x = gt.prev_x->row(y);
    float* prev_y = gt.prev_y->row(y);
    for_uncovered(t, cover, [&](int a, int z) {
        for (int x = a; x < z; ++x) {
            prev_x[x] = static_cast<float>(u.at(x));
            prev_y[x] = static_cast<float>(v.at(x));
        }
    });
}

}  // namespace scene_detail
}  // namespace binofeat
