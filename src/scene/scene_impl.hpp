// Internals of the scene generator: what one frame's rendering works with (the texel plan of each
// plane, where the views and the ground truth are written), the functions the files share, and
// SceneGenerator::Impl.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "algorithm/image.hpp"
#include "scene/geometry.hpp"
#include "scene/scene.hpp"
#include "scene/texture.hpp"

namespace binofeat {
namespace scene_detail {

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

// Where render_view writes the left view's ground truth, and the other cameras it needs.
struct GroundTruth {
    const Camera* left = nullptr;
    const Camera* prev = nullptr;  // null for frame 0
    double baseline = 0;
    std::vector<PlaneMap> right, prev_maps;  // per plane
    Plane<float>*disparity = nullptr, *prev_x = nullptr, *prev_y = nullptr;
};

// Where render_view writes a view: into `grey`, or quantised (plus `offset`) row by row into
// `bytes`.
struct ViewOut {
    Plane<float>* grey = nullptr;
    ImageU8* bytes = nullptr;
    float offset = 0;
};

// Rounds n intensities plus `offset` to 8 bits, saturating.
void quantize(const float* in, std::uint8_t* out, int n, float offset);

// Renders one view: per row, the span of pixels whose ray hits each plane, the nearest plane's
// texture sampled over each run, and (for the left view) the ground truth (render.cpp).
void render_view(const std::vector<SurfacePlane>& planes, const FramePlan& plan, const Camera& cam,
                 int w, int h, ViewOut out, GroundTruth* gt);

// Ground truth of the left pixels [b, e) of row y, which all see plane i (ground_truth.cpp).
void segment_truth(const std::vector<SurfacePlane>& planes, const PlaneMap& map, int i, int y,
                   int b, int e, GroundTruth& gt, std::vector<Span>& cover);

}  // namespace scene_detail

// The layout and the texture tiles, shared by copies of a generator.
struct SceneGenerator::Impl {
    std::vector<scene_detail::SurfacePlane> planes;
    std::size_t max_tiles;  // per plane and frame; beyond it the plane is sampled directly
    scene_detail::TileCache cache;

    explicit Impl(const SceneParams& p);

    // The texels the given views need from each plane, generating missing tiles (layout.cpp).
    scene_detail::FramePlan plan(const SceneParams& p,
                                 const std::vector<scene_detail::Camera>& views);
};

}  // namespace binofeat
