// Ray casting one view: per row, the span of pixels whose ray hits each plane, the row cut into
// runs of the nearest plane, each run sampled from its plane's tiles (or directly), and the
// intensities rounded to bytes.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "scene/geometry.hpp"
#include "scene/scene_impl.hpp"
#include "scene/texture.hpp"

namespace binofeat {
namespace scene_detail {
namespace {

// The pixels x in [0, n) of a row whose ray hits rectangle `pl`, given the row's world X and Y.
Span rect_span(const Affine& x, const Affine& y, const SurfacePlane& pl, int n) {
    return intersect(solve(x, pl.x0, pl.x1, false, n), solve(y, pl.y0, pl.y1, false, n));
}

struct Segment {
    int begin, end;
    int plane;  // -1: no plane
};

// Splits a row into runs of the nearest plane, given the span of each plane (nearest first).
void row_segments(const std::vector<Span>& spans, int w, std::vector<int>& cuts,
                  std::vector<Segment>& out) {
    cuts.assign({0, w});
    for (const Span& s : spans) {
        if (s.begin < s.end) {
            cuts.push_back(s.begin);
            cuts.push_back(s.end);
        }
    }
    std::sort(cuts.begin(), cuts.end());
    out.clear();
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const int a = cuts[k], b = cuts[k + 1];
        if (a >= b) continue;
        int owner = -1;
        for (int i = 0; i < static_cast<int>(spans.size()); ++i) {
            if (spans[i].begin <= a && a < spans[i].end) {
                owner = i;
                break;
            }
        }
        if (!out.empty() && out.back().plane == owner && out.back().end == a) {
            out.back().end = b;
        } else {
            out.push_back({a, b, owner});
        }
    }
}

// Samples pixels [b, e) of a row at local texel coordinates (u(x), v(x)) from the tiles. The
// texels a few pixels ahead are prefetched: tiles are short runs for the hardware prefetcher.
void sample_tiles(const Grid& g, const Affine& u, const Affine& v, int b, int e, float* row) {
    constexpr int kAhead = 16;  // pixels
    const float* const* tiles = g.tiles.data();
    const int ntu = g.ntu;
    const double umax = g.umax, vmax = g.vmax;
    auto clamp_u = [&](double x) { return std::min(std::max(x, 0.0), umax); };
    auto clamp_v = [&](double y) { return std::min(std::max(y, 0.0), vmax); };
    if (v.c1 == 0) {  // a row of a camera without roll: one row of texels
        const double vv = clamp_v(v.c0);
        const int iv = static_cast<int>(vv);
        const auto fv = static_cast<float>(vv - iv);
        const float* const* tile_row = tiles + (iv >> kTileBits) * ntu;
        const int offset = (iv & (kTile - 1)) * kStride;
        // Loops the compiler vectorises, each operation as the scalar code does it, so the bits
        // are the same: the texel coordinate of every pixel, then the pixels of each run that
        // stays in one tile (u is affine in x, so the runs are contiguous), from that tile.
        thread_local std::vector<int> column;
        thread_local std::vector<float> fraction;
        const std::size_t n = static_cast<std::size_t>(e - b);
        if (column.size() < n) {
            column.resize(n);
            fraction.resize(n);
        }
        int* __restrict iu = column.data();
        float* __restrict fu = fraction.data();
        for (int k = 0; k < e - b; ++k) {
            const double uu = clamp_u(u.at(b + k));
            const int i = static_cast<int>(uu);
            iu[k] = i;
            fu[k] = static_cast<float>(uu - i);
        }
        float* __restrict out = row + b;
        for (int k = 0; k < e - b;) {
            const int tile = iu[k] >> kTileBits;
            int end = k + 1;
            while (end < e - b && (iu[end] >> kTileBits) == tile) ++end;
            const float* __restrict top = tile_row[tile] + offset;
            const float* __restrict bottom = top + kStride;
            int j = k;
            for (; j < end; ++j) {
                const int t = iu[j] & (kTile - 1);
                const float upper = top[t] + fu[j] * (top[t + 1] - top[t]);
                const float lower = bottom[t] + fu[j] * (bottom[t + 1] - bottom[t]);
                out[j] = upper + fv * (lower - upper);
            }
            k = end;
        }
        return;
    }
    auto texel = [&](int iu, int iv) {
        return tiles[(iv >> kTileBits) * ntu + (iu >> kTileBits)] + (iv & (kTile - 1)) * kStride +
               (iu & (kTile - 1));
    };
    for (int x = b; x < e; ++x) {  // the rows of texels run obliquely: prefetch every pixel
        const float* ahead = texel(static_cast<int>(clamp_u(u.at(x + kAhead))),
                                   static_cast<int>(clamp_v(v.at(x + kAhead))));
        __builtin_prefetch(ahead);
        __builtin_prefetch(ahead + kStride);
        const double uu = clamp_u(u.at(x)), vv = clamp_v(v.at(x));
        const int iu = static_cast<int>(uu), iv = static_cast<int>(vv);
        row[x] = bilerp(texel(iu, iv), kStride, static_cast<float>(uu - iu),
                        static_cast<float>(vv - iv));
    }
}

}  // namespace

// Rounds n intensities plus `offset` to 8 bits, saturating.
void quantize(const float* in, std::uint8_t* out, int n, float offset) {
    for (int i = 0; i < n; ++i) {
        const float v = std::min(std::max(in[i] + offset, 0.0f), 255.0f);
        out[i] = static_cast<std::uint8_t>(static_cast<int>(v + 0.5f));
    }
}

// Renders one view: per row, the span of pixels whose ray hits each plane, the nearest plane's
// texture sampled over each run, and (for the left view) the ground truth.
void render_view(const std::vector<SurfacePlane>& planes, const FramePlan& plan, const Camera& cam,
                 int w, int h, ViewOut out, GroundTruth* gt) {
    const int n = static_cast<int>(planes.size());
    std::vector<float> scratch(out.grey ? 0 : w);
    std::vector<PlaneMap> maps(n);
    std::vector<double> scale(n), ou(n), ov(n);
    std::vector<std::unique_ptr<CellCache>> cells(n);
    for (int i = 0; i < n; ++i) {
        maps[i] = plane_map(cam, planes[i]);
        const Grid& g = plan.grids[i];
        scale[i] = planes[i].tex_scale * kTexel;
        ou[i] = g.direct ? 0.0 : static_cast<double>(g.tu0) * kTile;
        ov[i] = g.direct ? 0.0 : static_cast<double>(g.tv0) * kTile;
        if (g.direct) cells[i] = std::make_unique<CellCache>(planes[i].salt);
    }
    std::vector<Span> spans(n), cover;
    std::vector<int> cuts;
    std::vector<Segment> segments;
    for (int y = 0; y < h; ++y) {
        for (int i = 0; i < n; ++i) {
            if (!maps[i].front || !plan.grids[i].visible) {
                spans[i] = {};
            } else if (!planes[i].bounded) {
                spans[i] = {0, w};
            } else {
                spans[i] = rect_span(maps[i].row_x(y), maps[i].row_y(y), planes[i], w);
            }
        }
        row_segments(spans, w, cuts, segments);
        float* row = out.grey ? out.grey->row(y) : scratch.data();
        for (const Segment& s : segments) {
            const int i = s.plane;
            if (i < 0) {
                std::fill(row + s.begin, row + s.end, 0.0f);
                continue;
            }
            const Affine X = maps[i].row_x(y), Y = maps[i].row_y(y);
            const Affine u{X.c0 * scale[i] - ou[i], X.c1 * scale[i]};
            const Affine v{Y.c0 * scale[i] - ov[i], Y.c1 * scale[i]};
            if (plan.grids[i].direct) {
                sample_direct(planes[i], u, v, s.begin, s.end, row, *cells[i]);
            } else {
                sample_tiles(plan.grids[i], u, v, s.begin, s.end, row);
            }
            if (gt) segment_truth(planes, maps[i], i, y, s.begin, s.end, *gt, cover);
        }
        if (out.bytes) quantize(row, out.bytes->row(y), w, out.offset);
    }
}

}  // namespace scene_detail
}  // namespace binofeat
