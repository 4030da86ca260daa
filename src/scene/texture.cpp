// The planes' textures: the shapes of each texture cell and the value noise under them, computed
// into blocks of texels; the tiles of texels generated and cached for the frames; and sampling
// without tiles, evaluating each sample's four texels directly (far minified views).
#include "scene/texture.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "scene/geometry.hpp"

namespace binofeat {
namespace scene_detail {
namespace {

constexpr double kCell = 64.0;    // texture cell, texture units (~pixels at frame 0)
constexpr double kEdge = 1.0;     // width of a shape's soft edge, texture units
constexpr int kCellTexels = 128;  // kCell * kTexel
static_assert(kCell * kTexel == kCellTexels, "texture cells must be whole texels");
constexpr double kMaxReach = 29.3;  // of a shape: hypot(20, 20) + kEdge, rounded up
constexpr int kMaxReachTexels = static_cast<int>(kMaxReach * kTexel) + 1;

}  // namespace

// The shapes whose centres lie in texture cell (i, j): a pure function of the salt and the cell.
std::vector<Shape> cell_shapes(std::uint64_t salt, std::int64_t i, std::int64_t j) {
    const std::uint64_t h = hash(salt, i, j, 1000);
    const int count = 4 + static_cast<int>(h % 4);
    std::vector<Shape> shapes(count);
    for (int k = 0; k < count; ++k) {
        auto r = [&](int field) { return unit(hash(h, k, field)); };
        Shape& sh = shapes[k];
        sh.x = (i + r(0)) * kCell;
        sh.y = (j + r(1)) * kCell;
        const double size = 5.0 * std::pow(8.0, r(2));  // diameter 5..40, log-uniform
        sh.disc = r(3) < 0.5;
        sh.hx = size / 2;
        sh.hy = sh.disc ? sh.hx : sh.hx * (0.4 + 0.6 * r(4));
        const double a = r(5) * kPi;
        sh.c = std::cos(a);
        sh.s = std::sin(a);
        sh.grey = 15.0 + 225.0 * r(6);
        sh.reach = std::hypot(sh.hx, sh.hy) + kEdge;  // <= kMaxReach
    }
    return shapes;
}

namespace {

double lattice(std::uint64_t salt, std::int64_t i, std::int64_t j) {
    return 2.0 * unit(hash(salt, i, j)) - 1.0;
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) {  // b > 0
    const std::int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

double fade(double x) {
    return x * x * x * (x * (x * 6 - 15) + 10);
}

// Blends one soft-edged shape into the texels of a block (origin (i0, j0), ni x nj, row-major in
// acc) that lie within its reach; texels farther away would be left unchanged anyway.
void paint(const Shape& sh, std::int64_t i0, std::int64_t j0, int ni, int nj, double* acc) {
    const double fi0 = static_cast<double>(i0), fj0 = static_cast<double>(j0);
    if ((sh.x + sh.reach) * kTexel < fi0 || (sh.x - sh.reach) * kTexel > fi0 + (ni - 1) ||
        (sh.y + sh.reach) * kTexel < fj0 || (sh.y - sh.reach) * kTexel > fj0 + (nj - 1))
        return;
    const int a0 = static_cast<int>(std::max(0.0, std::ceil((sh.x - sh.reach) * kTexel) - fi0));
    const int a1 =
        static_cast<int>(std::min(ni - 1.0, std::floor((sh.x + sh.reach) * kTexel) - fi0));
    const int b0 = static_cast<int>(std::max(0.0, std::ceil((sh.y - sh.reach) * kTexel) - fj0));
    const int b1 =
        static_cast<int>(std::min(nj - 1.0, std::floor((sh.y + sh.reach) * kTexel) - fj0));
    for (int j = b0; j <= b1; ++j) {
        const double dy = (fj0 + j) / kTexel - sh.y;
        double* row = acc + static_cast<std::size_t>(j) * ni;
        for (int i = a0; i <= a1; ++i) {
            const double dx = (fi0 + i) / kTexel - sh.x;
            double sd;  // signed distance to the outline, negative inside
            if (sh.disc) {
                sd = std::sqrt(dx * dx + dy * dy) - sh.hx;
            } else {
                const double lx = sh.c * dx + sh.s * dy, ly = -sh.s * dx + sh.c * dy;
                sd = std::max(std::abs(lx) - sh.hx, std::abs(ly) - sh.hy);
            }
            const double alpha = std::clamp(0.5 - sd / kEdge, 0.0, 1.0);
            row[i] += alpha * (sh.grey - row[i]);
        }
    }
}

// Computes texels [i0, i0 + ni) x [j0, j0 + nj) of a plane's texture into `out` (row stride
// `stride`). Texel (i, j) holds the pattern at texture coordinates (i, j) / kTexel: value noise
// over four octaves (one lattice cell per wavelength, quintic interpolation) under soft-edged
// discs and rotated rectangles painted in the global raster order of their cells. A texel depends
// only on the plane and (i, j), never on the block it is computed in. `cells(ci, cj)` returns the
// shapes whose centres lie in texture cell (ci, cj).
template <typename Cells>
void generate_texels(const SurfacePlane& pl, std::int64_t i0, std::int64_t j0, int ni, int nj,
                     float* out, int stride, Cells&& cells, TexelScratch& scratch) {
    static const double kWave[] = {64, 32, 16, 8};
    static const double kAmp[] = {40, 24, 14, 8};
    std::vector<double>& acc = scratch.acc;
    std::vector<double>& wa = scratch.wa;
    std::vector<double>& lat = scratch.lat;
    std::vector<int>& col = scratch.col;
    acc.assign(static_cast<std::size_t>(ni) * nj, pl.base_grey);
    col.resize(ni);
    wa.resize(ni);
    for (int o = 0; o < 4; ++o) {
        const auto period =
            static_cast<std::int64_t>(kWave[o] * kTexel);  // texels per lattice cell
        const std::uint64_t salt = pl.salt + 101 + o;
        const std::int64_t li0 = floor_div(i0, period), lj0 = floor_div(j0, period);
        const int nli = static_cast<int>(floor_div(i0 + ni - 1, period) - li0) + 2;
        const int nlj = static_cast<int>(floor_div(j0 + nj - 1, period) - lj0) + 2;
        lat.resize(static_cast<std::size_t>(nli) * nlj);
        for (int b = 0; b < nlj; ++b)
            for (int a = 0; a < nli; ++a) lat[b * nli + a] = lattice(salt, li0 + a, lj0 + b);
        for (int i = 0; i < ni; ++i) {
            const std::int64_t c = floor_div(i0 + i, period);
            col[i] = static_cast<int>(c - li0);
            wa[i] = fade(static_cast<double>(i0 + i - c * period) / static_cast<double>(period));
        }
        for (int j = 0; j < nj; ++j) {
            const std::int64_t r = floor_div(j0 + j, period);
            const double b =
                fade(static_cast<double>(j0 + j - r * period) / static_cast<double>(period));
            const double* top = &lat[static_cast<std::size_t>(r - lj0) * nli];
            const double* bot = top + nli;
            double* row = &acc[static_cast<std::size_t>(j) * ni];
            for (int i = 0; i < ni; ++i) {
                const int c = col[i];
                const double a = wa[i];
                const double t = top[c] * (1 - a) + top[c + 1] * a;
                const double u = bot[c] * (1 - a) + bot[c + 1] * a;
                row[i] += kAmp[o] * (t * (1 - b) + u * b);
            }
        }
    }
    // Only shapes centred within kMaxReach of the block can touch it.
    const std::int64_t ci0 = floor_div(i0 - kMaxReachTexels, kCellTexels);
    const std::int64_t ci1 = floor_div(i0 + ni - 1 + kMaxReachTexels, kCellTexels);
    const std::int64_t cj0 = floor_div(j0 - kMaxReachTexels, kCellTexels);
    const std::int64_t cj1 = floor_div(j0 + nj - 1 + kMaxReachTexels, kCellTexels);
    for (std::int64_t cj = cj0; cj <= cj1; ++cj)
        for (std::int64_t ci = ci0; ci <= ci1; ++ci)
            for (const Shape& sh : cells(ci, cj)) paint(sh, i0, j0, ni, nj, acc.data());
    for (int j = 0; j < nj; ++j)
        for (int i = 0; i < ni; ++i)
            out[static_cast<std::size_t>(j) * stride + i] =
                static_cast<float>(acc[static_cast<std::size_t>(j) * ni + i]);
}

}  // namespace

TilePtr TileCache::get(int index, const SurfacePlane& pl, std::int64_t a, std::int64_t b) {
    Entry& e = tiles_[TileKey{index, a, b}];
    if (!e.tile) {
        auto tile = std::make_shared<Tile>(static_cast<std::size_t>(kStride) * kStride);
        std::vector<Shape> shapes;
        generate_texels(
            pl, a * kTile, b * kTile, kStride, kStride, tile->data(), kStride,
            [&](std::int64_t ci, std::int64_t cj) -> const std::vector<Shape>& {
                shapes = cell_shapes(pl.salt, ci, cj);
                return shapes;
            },
            scratch_);
        e.tile = std::move(tile);
    }
    e.stamp = clock_;
    return e.tile;
}

std::vector<TilePtr> TileCache::get_all(const std::vector<Request>& requests) {
    std::vector<TilePtr> out(requests.size());
    std::vector<std::size_t> missing;
    for (std::size_t k = 0; k < requests.size(); ++k) {
        const Request& r = requests[k];
        Entry& e = tiles_[TileKey{r.index, r.a, r.b}];
        e.stamp = clock_;
        if (e.tile) {
            out[k] = e.tile;
        } else {
            missing.push_back(k);
        }
    }
    // Isolated: while this thread waits for the tiles it takes no other task of its arena, which
    // could be a render of the same generator waiting for the mutex this caller holds.
    tbb::this_task_arena::isolate([&] {
        tbb::parallel_for(std::size_t{0}, missing.size(), [&](std::size_t m) {
            const Request& r = requests[missing[m]];
            auto tile = std::make_shared<Tile>(static_cast<std::size_t>(kStride) * kStride);
            thread_local TexelScratch scratch;  // kept: fresh buffers this size fault their pages
            std::vector<Shape> shapes;
            generate_texels(
                *r.plane, r.a * kTile, r.b * kTile, kStride, kStride, tile->data(), kStride,
                [&](std::int64_t ci, std::int64_t cj) -> const std::vector<Shape>& {
                    shapes = cell_shapes(r.plane->salt, ci, cj);
                    return shapes;
                },
                scratch);
            out[missing[m]] = std::move(tile);
        });
    });
    for (const std::size_t k : missing) {
        const Request& r = requests[k];
        tiles_[TileKey{r.index, r.a, r.b}].tile = out[k];
    }
    return out;
}

void TileCache::trim() {
    if (tiles_.size() <= budget_) return;
    std::vector<std::pair<std::uint64_t, TileKey>> old;
    for (const auto& [key, e] : tiles_)
        if (e.stamp != clock_) old.emplace_back(e.stamp, key);
    std::sort(old.begin(), old.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    const std::size_t excess = tiles_.size() - budget_;
    for (std::size_t k = 0; k < old.size() && k < excess; ++k) tiles_.erase(old[k].second);
}

// Samples pixels [b, e) of a row at global texel coordinates (u(x), v(x)), computing the four
// texels of each sample directly: the same values as the tiles, at a much higher cost per pixel.
void sample_direct(const SurfacePlane& pl, const Affine& u, const Affine& v, int b, int e,
                   float* row, CellCache& cells) {
    float t[4];
    TexelScratch scratch;
    auto shapes = [&](std::int64_t ci, std::int64_t cj) -> const std::vector<Shape>& {
        return cells.get(ci, cj);
    };
    for (int x = b; x < e; ++x) {
        const double uu = std::clamp(u.at(x), -kMaxTexel, kMaxTexel);
        const double vv = std::clamp(v.at(x), -kMaxTexel, kMaxTexel);
        const double fu = std::floor(uu), fv = std::floor(vv);
        cells.trim();
        generate_texels(pl, static_cast<std::int64_t>(fu), static_cast<std::int64_t>(fv), 2, 2, t,
                        2, shapes, scratch);
        row[x] = bilerp(t, 2, static_cast<float>(uu - fu), static_cast<float>(vv - fv));
    }
}

}  // namespace scene_detail
}  // namespace binofeat
