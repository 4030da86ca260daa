#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace binofeat {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxDisparity = 128.0;
constexpr double kCell = 64.0;                // texture cell, texture units (~pixels at frame 0)
constexpr double kEdge = 1.0;                 // width of a shape's soft edge, texture units
constexpr double kBackgroundDisparity = 6.0;  // at frame 0 and 640 wide
constexpr int kMaxFrames = 1000000;

// Texture rasters: kTexel texels per texture unit, stored in square tiles of kTile x kTile texels
// plus a one-texel apron on the right and bottom (a copy of the neighbours' first column and row)
// so that every bilinear sample reads a single tile.
constexpr double kTexel = 2.0;
constexpr int kTileBits = 7;
constexpr int kTile = 1 << kTileBits;
constexpr int kStride = kTile + 1;
constexpr int kCellTexels = 128;  // kCell * kTexel
static_assert(kCell * kTexel == kCellTexels, "texture cells must be whole texels");
constexpr double kMaxReach = 29.3;  // of a shape: hypot(20, 20) + kEdge, rounded up
constexpr int kMaxReachTexels = static_cast<int>(kMaxReach * kTexel) + 1;
constexpr double kMaxTexel = 1099511627776.0;  // 2^40: farther texels are clamped (direct path)

std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

std::uint64_t hash(std::uint64_t a, std::int64_t b, std::int64_t c = 0, std::int64_t d = 0) {
    std::uint64_t h = mix(a);
    h = mix(h ^ static_cast<std::uint64_t>(b));
    h = mix(h ^ static_cast<std::uint64_t>(c));
    return mix(h ^ static_cast<std::uint64_t>(d));
}

// Uniform in [0, 1).
double unit(std::uint64_t h) {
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

// The background and four nearer rectangles. Depths are set from the disparity each plane has at
// frame 0 and the rectangles' extents from where they appear in the frame-0 image.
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

Camera make_camera(const SceneParams& p, int frame, bool right) {
    const double a = frame * p.rotation_deg * kPi / 180.0;
    Camera cam{};
    cam.c = std::cos(a);
    cam.s = std::sin(a);
    cam.cx = frame * p.motion_x;
    cam.cy = frame * p.motion_y;
    cam.cz = frame * p.motion_z;
    if (right) {  // the baseline lies along the camera's own x axis
        cam.cx += cam.c * p.baseline;
        cam.cy += cam.s * p.baseline;
    }
    cam.f = p.focal_px * std::pow(p.zoom, frame);
    cam.px = (p.width - 1) / 2.0;
    cam.py = (p.height - 1) / 2.0;
    return cam;
}

struct Shape {
    double x, y;    // centre, texture units
    double hx, hy;  // radius of a disc (hx) or half sides of a rectangle
    double c, s;    // rectangle orientation
    double grey;
    double reach;  // no effect farther than this from the centre (< kCell)
    bool disc;
};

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

// Working memory of generate_texels, kept between calls.
struct TexelScratch {
    std::vector<double> acc, wa, lat;
    std::vector<int> col;
};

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

// Bilinear interpolation between t[0], t[1] (one row) and t[stride], t[stride + 1] (the next).
inline float bilerp(const float* t, int stride, float fu, float fv) {
    const float top = t[0] + fu * (t[1] - t[0]);
    const float bot = t[stride] + fu * (t[stride + 1] - t[stride]);
    return top + fv * (bot - top);
}

using Tile = std::vector<float>;  // kStride x kStride texels, row-major
using TilePtr = std::shared_ptr<const Tile>;

struct TileKey {
    int plane;
    std::int64_t a, b;  // tile (a, b) holds texels [a, a + 1] * kTile x [b, b + 1] * kTile
    bool operator==(const TileKey& o) const { return plane == o.plane && a == o.a && b == o.b; }
};

struct TileKeyHash {
    std::size_t operator()(const TileKey& k) const {
        return static_cast<std::size_t>(hash(static_cast<std::uint64_t>(k.plane), k.a, k.b));
    }
};

// The texture tiles generated so far; beyond `budget` tiles the least recently used are dropped
// (they are regenerated identically when needed again). Callers hold `mutex`.
class TileCache {
  public:
    std::mutex mutex;

    explicit TileCache(std::size_t budget) : budget_(budget) {}

    // Starts the requests of one frame: tiles requested from now on are kept by trim().
    void begin_frame() { ++clock_; }

    TilePtr get(int index, const SurfacePlane& pl, std::int64_t a, std::int64_t b) {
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

    void trim() {
        if (tiles_.size() <= budget_) return;
        std::vector<std::pair<std::uint64_t, TileKey>> old;
        for (const auto& [key, e] : tiles_)
            if (e.stamp != clock_) old.emplace_back(e.stamp, key);
        std::sort(old.begin(), old.end(),
                  [](const auto& x, const auto& y) { return x.first < y.first; });
        const std::size_t excess = tiles_.size() - budget_;
        for (std::size_t k = 0; k < old.size() && k < excess; ++k) tiles_.erase(old[k].second);
    }

  private:
    struct Entry {
        TilePtr tile;
        std::uint64_t stamp = 0;
    };
    std::unordered_map<TileKey, Entry, TileKeyHash> tiles_;
    TexelScratch scratch_;
    std::size_t budget_;
    std::uint64_t clock_ = 0;
};

// Shapes of the cells the direct (tile-less) path has visited, per plane and render.
class CellCache {
  public:
    explicit CellCache(std::uint64_t salt) : salt_(salt) {}

    const std::vector<Shape>& get(std::int64_t i, std::int64_t j) {
        auto it = cells_.find({i, j});
        if (it == cells_.end())
            it = cells_.emplace(std::make_pair(i, j), cell_shapes(salt_, i, j)).first;
        return it->second;
    }

    // Bounds the memory; call only while no reference from get() is in use.
    void trim() {
        if (cells_.size() > 100000) cells_.clear();
    }

  private:
    struct KeyHash {
        std::size_t operator()(const std::pair<std::int64_t, std::int64_t>& k) const {
            return static_cast<std::size_t>(hash(0, k.first, k.second));
        }
    };
    std::uint64_t salt_;
    std::unordered_map<std::pair<std::int64_t, std::int64_t>, std::vector<Shape>, KeyHash> cells_;
};

// The texels one frame needs from one plane: a block of cached tiles, or direct evaluation of
// each sample's four texels when that block would be too large (a far minified view).
struct Grid {
    bool visible = false;  // the plane may appear in the frame's views
    bool direct = false;
    std::int64_t tu0 = 0, tv0 = 0;  // first tile
    int ntu = 0, ntv = 0;
    std::vector<const float*> tiles;  // ntv rows of ntu
    double umax = 0, vmax = 0;        // bounds of the local texel coordinates of a sample
};

struct FramePlan {
    std::vector<Grid> grids;    // per plane
    std::vector<TilePtr> keep;  // the tiles the grids point into
};

// c0 + x * c1.
struct Affine {
    double c0, c1;
    double at(double x) const { return c0 + x * c1; }
};

struct Span {
    int begin = 0, end = 0;
};

Span intersect(Span a, Span b) {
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

Span solve(const Affine& a, double lo, double hi, bool closed, int n) {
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
        auto texel = [&](int iu) {
            return tile_row[iu >> kTileBits] + offset + (iu & (kTile - 1));
        };
        for (int x = b; x < e; ++x) {
            if ((x & 7) == 0) {
                const float* ahead = texel(static_cast<int>(clamp_u(u.at(x + kAhead))));
                __builtin_prefetch(ahead);
                __builtin_prefetch(ahead + kStride);
            }
            const double uu = clamp_u(u.at(x));
            const int iu = static_cast<int>(uu);
            row[x] = bilerp(texel(iu), kStride, static_cast<float>(uu - iu), fv);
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

// Where render_view writes the left view's ground truth, and the other cameras it needs.
struct GroundTruth {
    const Camera* left = nullptr;
    const Camera* prev = nullptr;  // null for frame 0
    double baseline = 0;
    std::vector<PlaneMap> right, prev_maps;  // per plane
    Plane<float>*disparity = nullptr, *prev_x = nullptr, *prev_y = nullptr;
};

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

// Rounds n intensities plus `offset` to 8 bits, saturating.
void quantize(const float* in, std::uint8_t* out, int n, float offset) {
    for (int i = 0; i < n; ++i) {
        const float v = std::min(std::max(in[i] + offset, 0.0f), 255.0f);
        out[i] = static_cast<std::uint8_t>(static_cast<int>(v + 0.5f));
    }
}

// Where render_view writes a view: into `grey`, or quantised (plus `offset`) row by row into
// `bytes`.
struct ViewOut {
    Plane<float>* grey = nullptr;
    ImageU8* bytes = nullptr;
    float offset = 0;
};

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

void jpeg_round_trip(ImageU8& img, int quality) {
    cv::Mat m(img.height, img.width, CV_8U, img.data.data());
    std::vector<std::uint8_t> buf;
    cv::imencode(".jpg", m, buf, {cv::IMWRITE_JPEG_QUALITY, quality});
    cv::Mat dec = cv::imdecode(buf, cv::IMREAD_GRAYSCALE);
    if (dec.rows != img.height || dec.cols != img.width || dec.type() != CV_8U)
        throw std::runtime_error("scene: JPEG round trip failed");
    for (int y = 0; y < img.height; ++y)
        std::copy(dec.ptr<std::uint8_t>(y), dec.ptr<std::uint8_t>(y) + img.width, img.row(y));
}

// Brightness, blur, noise and quantisation, in that order, for views that need the whole float
// image (blur or noise); the others are quantised row by row as they are rendered. JPEG follows.
ImageU8 degrade(Plane<float>& img, const SceneParams& p, int frame, int view) {
    const float offset = static_cast<float>(frame * p.brightness_step);
    for (float& v : img.data) v += offset;
    if (p.blur_sigma > 0) {
        cv::Mat m(img.height, img.width, CV_32F, img.data.data());
        cv::GaussianBlur(m.clone(), m, cv::Size(0, 0), p.blur_sigma, p.blur_sigma,
                         cv::BORDER_REFLECT_101);
    }
    if (p.noise_sigma > 0) {  // Box-Muller on a counter-based generator: portable bytes
        const std::uint64_t salt = hash(mix(p.seed), 23, frame, view);
        for (std::size_t i = 0; i < img.data.size(); ++i) {
            const double u1 = 1.0 - unit(hash(salt, static_cast<std::int64_t>(i), 0));
            const double u2 = unit(hash(salt, static_cast<std::int64_t>(i), 1));
            img.data[i] += static_cast<float>(p.noise_sigma * std::sqrt(-2.0 * std::log(u1)) *
                                              std::cos(2.0 * kPi * u2));
        }
    }
    ImageU8 out(img.width, img.height);
    quantize(img.data.data(), out.data.data(), static_cast<int>(img.data.size()), 0.0f);
    return out;
}

void require(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("scene: " + what);
}

// The first frame in [0, count) that the motion and zoom make impossible (count if none); `why`
// gets the reason.
int first_impossible_frame(const SceneParams& p, int count, std::string* why) {
    const double nearest = make_layout(p).front().z;
    for (int k = 0; k < count; ++k) {
        const Camera cam = make_camera(p, k, false);
        const double depth = nearest - cam.cz;
        const char* problem = nullptr;
        if (!(std::isfinite(cam.f) && cam.f >= 1 && cam.f <= 1e7)) {
            problem = "zoom takes the focal length outside 1..1e7 pixels";
        } else if (!(depth > 0)) {
            problem = "motion_z takes the camera past the nearest plane";
        } else if (!(cam.f * p.baseline / depth <= kMaxDisparity)) {
            problem = "motion_z/zoom bring the nearest plane above 128 px disparity";
        }
        if (problem) {
            if (why) *why = std::string(problem) + " at frame " + std::to_string(k);
            return k;
        }
    }
    return count;
}

}  // namespace

// The layout and the texture tiles, shared by copies of a generator.
struct SceneGenerator::Impl {
    std::vector<SurfacePlane> planes;
    std::size_t max_tiles;  // per plane and frame; beyond it the plane is sampled directly
    TileCache cache;

    explicit Impl(const SceneParams& p)
        : planes(make_layout(p)),
          max_tiles(std::max<std::size_t>(
              64, 12 * static_cast<std::size_t>(p.width) * p.height / (kTile * kTile) + 1)),
          cache(3 * max_tiles) {}

    // The texels the given views need from each plane, generating missing tiles.
    FramePlan plan(const SceneParams& p, const std::vector<Camera>& views) {
        const double inf = std::numeric_limits<double>::infinity();
        FramePlan out;
        out.grids.resize(planes.size());
        std::lock_guard<std::mutex> lock(cache.mutex);
        cache.begin_frame();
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
                for (int a = 0; a < g.ntu; ++a) {
                    TilePtr tile = cache.get(i, pl, tu0 + a, tv0 + b);
                    g.tiles[static_cast<std::size_t>(b) * g.ntu + a] = tile->data();
                    out.keep.push_back(std::move(tile));
                }
            }
        }
        cache.trim();
        return out;
    }
};

SceneGenerator::SceneGenerator(const SceneParams& p) : params_(p) {
    auto finite = [](double v) { return std::isfinite(v); };
    require(p.width >= 64 && p.width <= 16384, "width must be in 64..16384 pixels");
    require(p.height >= 64 && p.height <= 16384, "height must be in 64..16384 pixels");
    require(p.frames >= 1 && p.frames <= 1000000, "frames must be in 1..1000000");
    require(finite(p.focal_px) && p.focal_px > 0, "focal_px must be > 0");
    require(finite(p.baseline) && p.baseline > 0, "baseline must be > 0");
    require(finite(p.motion_x) && finite(p.motion_y) && finite(p.motion_z),
            "motion_x, motion_y and motion_z must be finite");
    require(finite(p.rotation_deg), "rotation_deg must be finite");
    require(finite(p.zoom) && p.zoom > 0, "zoom must be > 0");
    require(finite(p.blur_sigma) && p.blur_sigma >= 0 && p.blur_sigma <= 50,
            "blur_sigma must be in 0..50 pixels");
    require(finite(p.noise_sigma) && p.noise_sigma >= 0 && p.noise_sigma <= 255,
            "noise_sigma must be in 0..255 grey levels");
    require(finite(p.brightness_step), "brightness_step must be finite");
    require(p.jpeg_quality >= 0 && p.jpeg_quality <= 100, "jpeg_quality must be in 0..100");

    std::string why;
    require(first_impossible_frame(p, p.frames, &why) == p.frames, why);

    impl_ = std::make_shared<Impl>(p);
    impl_->plan(p, {make_camera(p, 0, false), make_camera(p, 0, true)});  // frame 0's tiles
}

int SceneGenerator::max_frames(const SceneParams& p) {
    return first_impossible_frame(p, kMaxFrames, nullptr);
}

SceneFrame SceneGenerator::render(int frame, bool with_ground_truth) const {
    const SceneParams& p = params_;
    if (frame < 0 || frame >= p.frames)
        throw std::out_of_range("scene: frame " + std::to_string(frame) + " outside 0.." +
                                std::to_string(p.frames - 1));
    const int w = p.width, h = p.height;
    const std::vector<SurfacePlane>& planes = impl_->planes;
    const Camera left = make_camera(p, frame, false), right = make_camera(p, frame, true);
    const FramePlan plan = impl_->plan(p, {left, right});

    SceneFrame out;
    GroundTruth gt;
    const Camera prev = make_camera(p, frame > 0 ? frame - 1 : 0, false);
    if (with_ground_truth) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        out.disparity = Plane<float>(w, h, nan);
        out.prev_x = Plane<float>(w, h, nan);
        out.prev_y = Plane<float>(w, h, nan);
        gt.left = &left;
        gt.prev = frame > 0 ? &prev : nullptr;
        gt.baseline = p.baseline;
        for (const SurfacePlane& pl : planes) {
            gt.right.push_back(plane_map(right, pl));
            gt.prev_maps.push_back(plane_map(prev, pl));
        }
        gt.disparity = &out.disparity;
        gt.prev_x = &out.prev_x;
        gt.prev_y = &out.prev_y;
    }
    GroundTruth* truth = with_ground_truth ? &gt : nullptr;
    if (p.blur_sigma > 0 || p.noise_sigma > 0) {
        Plane<float> lf(w, h), rf(w, h);
        render_view(planes, plan, left, w, h, {&lf, nullptr, 0.0f}, truth);
        render_view(planes, plan, right, w, h, {&rf, nullptr, 0.0f}, nullptr);
        out.left = degrade(lf, p, frame, 0);
        out.right = degrade(rf, p, frame, 1);
    } else {
        const auto offset = static_cast<float>(frame * p.brightness_step);
        out.left = ImageU8(w, h);
        out.right = ImageU8(w, h);
        render_view(planes, plan, left, w, h, {nullptr, &out.left, offset}, truth);
        render_view(planes, plan, right, w, h, {nullptr, &out.right, offset}, nullptr);
    }
    if (p.jpeg_quality > 0) {
        jpeg_round_trip(out.left, p.jpeg_quality);
        jpeg_round_trip(out.right, p.jpeg_quality);
    }
    return out;
}

bool apply_homography(const double H[9], double x, double y, double& ox, double& oy) {
    const double w = H[6] * x + H[7] * y + H[8];
    const double scale = std::abs(H[6] * x) + std::abs(H[7] * y) + std::abs(H[8]);
    if (!std::isfinite(w) || std::abs(w) <= 1e-12 * scale) return false;
    const double u = (H[0] * x + H[1] * y + H[2]) / w;
    const double v = (H[3] * x + H[4] * y + H[5]) / w;
    if (!std::isfinite(u) || !std::isfinite(v)) return false;
    ox = u;
    oy = v;
    return true;
}

}  // namespace binofeat
