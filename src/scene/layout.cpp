// The world the generator renders: the layout of the five planes, the cameras of each frame,
// where a camera's rays meet a plane, and each frame's plan of the texels it needs from each plane
// (which generates the missing tiles).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <mutex>
#include <utility>
#include <vector>

#include "scene/geometry.hpp"
#include "scene/scene.hpp"
#include "scene/scene_impl.hpp"
#include "scene/texture.hpp"

namespace binofeat {
namespace scene_detail {
namespace {

constexpr double kBackgroundDisparity = 6.0;  // at frame 0 and 640 wide

}  // namespace

std::vector<SurfacePlane> make_layout(const SceneParams& p) {
    struct Box {
        double u0, u1, v0, v1, d;
    };
    static const Box kBoxes[] = {{0.05, 0.40, 0.10, 0.55, 18.0},
                                 {0.55, 0.92, 0.08, 0.45, 28.0},
                                 {0.30, 0.65, 0.45, 0.85, 40.0},
                                 {0.58, 0.85, 0.52, 0.90, 52.0}};
    const double ws = std::min(1.0, p.width / 640.0);
    const double fb = p.focal_px * p.baseline;
    const double px = (p.width - 1) / 2.0, py = (p.height - 1) / 2.0;
    const std::uint64_t seed = mix(p.seed);
    std::vector<SurfacePlane> planes;
    int index = 0;
    for (const Box& b : kBoxes) {
        SurfacePlane s{};
        s.z = fb / (b.d * ws);
        s.bounded = true;
        s.x0 = (b.u0 * p.width - px) * s.z / p.focal_px;
        s.x1 = (b.u1 * p.width - px) * s.z / p.focal_px;
        s.y0 = (b.v0 * p.height - py) * s.z / p.focal_px;
        s.y1 = (b.v1 * p.height - py) * s.z / p.focal_px;
        s.salt = hash(seed, 17, index++);
        s.base_grey = 60.0 + 130.0 * unit(hash(s.salt, 1));
        planes.push_back(s);
    }
    SurfacePlane bg{};
    bg.z = fb / (kBackgroundDisparity * ws);
    bg.bounded = false;
    bg.salt = hash(seed, 17, index);
    bg.base_grey = 128.0;
    planes.push_back(bg);
    std::sort(planes.begin(), planes.end(),
              [](const SurfacePlane& a, const SurfacePlane& b) { return a.z < b.z; });
    for (SurfacePlane& s : planes) s.tex_scale = p.focal_px / s.z;
    return planes;
}

double camera_focal(const SceneParams& p, int frame) {
    return p.focal_px * std::pow(p.zoom, frame);
}

double camera_depth(const SceneParams& p, int frame) {
    return frame * p.motion_z;
}

Camera make_camera(const SceneParams& p, int frame, bool right) {
    const double a = frame * p.rotation_deg * kPi / 180.0;
    Camera cam{};
    cam.c = std::cos(a);
    cam.s = std::sin(a);
    cam.cx = frame * p.motion_x;
    cam.cy = frame * p.motion_y;
    cam.cz = camera_depth(p, frame);
    if (right) {  // the baseline lies along the camera's own x axis
        cam.cx += cam.c * p.baseline;
        cam.cy += cam.s * p.baseline;
    }
    cam.f = camera_focal(p, frame);
    cam.px = (p.width - 1) / 2.0;
    cam.py = (p.height - 1) / 2.0;
    return cam;
}

PlaneMap plane_map(const Camera& cam, const SurfacePlane& pl) {
    // The ray through (x, y) has direction ((c a - s b), (s a + c b), 1), a = (x - px) / f,
    // b = (y - py) / f, and meets the plane at depth t.
    PlaneMap m;
    const double t = pl.z - cam.cz;
    m.front = t > 0;
    const double g = t / cam.f;
    m.xx = g * cam.c;
    m.xy = -g * cam.s;
    m.x00 = cam.cx + g * (-cam.c * cam.px + cam.s * cam.py);
    m.yx = g * cam.s;
    m.yy = g * cam.c;
    m.y00 = cam.cy + g * (-cam.s * cam.px - cam.c * cam.py);
    return m;
}

}  // namespace scene_detail

using namespace scene_detail;

SceneGenerator::Impl::Impl(const SceneParams& p)
    : planes(make_layout(p)),
      max_tiles(std::max<std::size_t>(
          64, 12 * static_cast<std::size_t>(p.width) * p.height / (kTile * kTile) + 1)),
      cache(3 * max_tiles) {}

FramePlan SceneGenerator::Impl::plan(const SceneParams& p, const std::vector<Camera>& views) {
    const double inf = std::numeric_limits<double>::infinity();
    FramePlan out;
    out.grids.resize(planes.size());
    std::lock_guard<std::mutex> lock(cache.mutex);
    cache.begin_frame();
    std::vector<TileCache::Request> requests;
    for (int i = 0; i < static_cast<int>(planes.size()); ++i) {
        const SurfacePlane& pl = planes[i];
        Grid& g = out.grids[i];
        const double k = pl.tex_scale * kTexel;
        double u0 = inf, v0 = inf, u1 = -inf, v1 = -inf;
        for (const Camera& cam : views) {  // the rays through the image corners bound the rest
            const PlaneMap m = plane_map(cam, pl);
            if (!m.front) continue;
            for (int c = 0; c < 4; ++c) {
                const double x = (c & 1) ? p.width : -1.0, y = (c & 2) ? p.height : -1.0;
                const double u = (m.x00 + x * m.xx + y * m.xy) * k;
                const double v = (m.y00 + x * m.yx + y * m.yy) * k;
                u0 = std::min(u0, u), u1 = std::max(u1, u);
                v0 = std::min(v0, v), v1 = std::max(v1, v);
            }
        }
        u0 -= 2, v0 -= 2, u1 += 2, v1 += 2;  // margins for rounding
        if (pl.bounded) {
            u0 = std::max(u0, pl.x0 * k - 2), u1 = std::min(u1, pl.x1 * k + 2);
            v0 = std::max(v0, pl.y0 * k - 2), v1 = std::min(v1, pl.y1 * k + 2);
        }
        if (!(u0 <= u1 && v0 <= v1)) continue;  // not in view (or not in front)
        g.visible = true;
        if (!(u0 >= -kMaxTexel && u1 <= kMaxTexel && v0 >= -kMaxTexel && v1 <= kMaxTexel)) {
            g.direct = true;
            continue;
        }
        const auto tu0 = static_cast<std::int64_t>(std::floor(u0 / kTile));
        const auto tv0 = static_cast<std::int64_t>(std::floor(v0 / kTile));
        const auto tu1 = static_cast<std::int64_t>(std::floor(u1 / kTile));
        const auto tv1 = static_cast<std::int64_t>(std::floor(v1 / kTile));
        if (static_cast<double>(tu1 - tu0 + 1) * static_cast<double>(tv1 - tv0 + 1) >
            static_cast<double>(max_tiles)) {
            g.direct = true;
            continue;
        }
        g.tu0 = tu0, g.tv0 = tv0;
        g.ntu = static_cast<int>(tu1 - tu0 + 1), g.ntv = static_cast<int>(tv1 - tv0 + 1);
        g.umax = g.ntu * static_cast<double>(kTile) - 1e-6;
        g.vmax = g.ntv * static_cast<double>(kTile) - 1e-6;
        g.tiles.resize(static_cast<std::size_t>(g.ntu) * g.ntv);
        for (int b = 0; b < g.ntv; ++b) {
            for (int a = 0; a < g.ntu; ++a) requests.push_back({i, &pl, tu0 + a, tv0 + b});
        }
    }
    // The tiles of every grid at once, so that those missing are generated side by side.
    out.keep = cache.get_all(requests);
    std::size_t k = 0;
    for (Grid& g : out.grids) {
        for (const float*& tile : g.tiles) tile = out.keep[k++]->data();
    }
    cache.trim();
    return out;
}

}  // namespace binofeat
