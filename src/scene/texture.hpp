// Internals of the scene generator: the planes' textures as texel rasters, the cache of generated
// tiles, and sampling without tiles (texture.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

#include "scene/geometry.hpp"

namespace binofeat {
namespace scene_detail {

// Texture rasters: kTexel texels per texture unit, stored in square tiles of kTile x kTile texels
// plus a one-texel apron on the right and bottom (a copy of the neighbours' first column and row)
// so that every bilinear sample reads a single tile.
constexpr double kTexel = 2.0;
constexpr int kTileBits = 7;
constexpr int kTile = 1 << kTileBits;
constexpr int kStride = kTile + 1;
constexpr double kMaxTexel = 1099511627776.0;  // 2^40: farther texels are clamped (direct path)

struct Shape {
    double x, y;    // centre, texture units
    double hx, hy;  // radius of a disc (hx) or half sides of a rectangle
    double c, s;    // rectangle orientation
    double grey;
    double reach;  // no effect farther than this from the centre (< kCell)
    bool disc;
};

// The shapes whose centres lie in texture cell (i, j): a pure function of the salt and the cell.
std::vector<Shape> cell_shapes(std::uint64_t salt, std::int64_t i, std::int64_t j);

// Working memory of generate_texels, kept between calls.
struct TexelScratch {
    std::vector<double> acc, wa, lat;
    std::vector<int> col;
};

// Bilinear interpolation between t[0], t[1] (one row) and t[stride], t[stride + 1] (the next).
inline float bilerp(const float* t, int stride, float fu, float fv) {
    const float top = t[0] + fu * (t[1] - t[0]);
    const float bot = t[stride] + fu * (t[stride + 1] - t[stride]);
    return top + fv * (bot - top);
}

// An allocator whose value-initialisation leaves floats as they are: a tile's texels are all
// written by the generator, so clearing them first would only cost time.
template <typename T>
struct UninitialisedAllocator : std::allocator<T> {
    template <typename U>
    struct rebind {
        using other = UninitialisedAllocator<U>;
    };
    UninitialisedAllocator() = default;
    template <typename U>
    UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
    template <typename U>
    void construct(U* p) noexcept {  // any other construction: std::allocator_traits' own
        ::new (static_cast<void*>(p)) U;
    }
};
// kStride x kStride texels, row-major; every texel written by generate_texels.
using Tile = std::vector<float, UninitialisedAllocator<float>>;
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

    TilePtr get(int index, const SurfacePlane& pl, std::int64_t a, std::int64_t b);

    // get() of each request, in order; the tiles not in the cache are generated in parallel
    // (oneTBB). A tile is a function of its key alone, so the bytes do not depend on the threads.
    struct Request {
        int index;
        const SurfacePlane* plane;
        std::int64_t a, b;
    };
    std::vector<TilePtr> get_all(const std::vector<Request>& requests);

    void trim();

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

// Samples pixels [b, e) of a row at global texel coordinates (u(x), v(x)), computing the four
// texels of each sample directly: the same values as the tiles, at a much higher cost per pixel.
void sample_direct(const SurfacePlane& pl, const Affine& u, const Affine& v, int b, int e,
                   float* row, CellCache& cells);

}  // namespace scene_detail
}  // namespace binofeat
