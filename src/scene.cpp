#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace binofeat {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxDisparity = 128.0;
constexpr double kCell = 64.0;                // texture cell, texture units (~pixels at frame 0)
constexpr double kEdge = 1.0;                 // width of a shape's soft edge, texture units
constexpr double kBackgroundDisparity = 6.0;  // at frame 0 and 640 wide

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

struct Hit {
    int plane = -1;
    double x = 0, y = 0;  // world point on the plane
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

// World direction (z component 1) of the ray through pixel (u, v).
void ray(const Camera& cam, double u, double v, double& dx, double& dy) {
    const double a = (u - cam.px) / cam.f, b = (v - cam.py) / cam.f;
    dx = cam.c * a - cam.s * b;
    dy = cam.s * a + cam.c * b;
}

// The nearest plane along the ray through (u, v); plane = -1 if none lies in front.
Hit cast(const std::vector<SurfacePlane>& planes, const Camera& cam, double u, double v) {
    double dx, dy;
    ray(cam, u, v, dx, dy);
    for (int i = 0; i < static_cast<int>(planes.size()); ++i) {
        const SurfacePlane& s = planes[i];
        const double t = s.z - cam.cz;
        if (t <= 0) continue;
        const double x = cam.cx + t * dx, y = cam.cy + t * dy;
        if (!s.bounded || (x >= s.x0 && x < s.x1 && y >= s.y0 && y < s.y1)) return {i, x, y};
    }
    return {};
}

// Projects the world point (x, y, z); false if it is not in front of the camera.
bool project(const Camera& cam, double x, double y, double z, double& u, double& v) {
    const double dx = x - cam.cx, dy = y - cam.cy, dz = z - cam.cz;
    if (dz <= 0) return false;
    u = cam.px + cam.f * (cam.c * dx + cam.s * dy) / dz;
    v = cam.py + cam.f * (-cam.s * dx + cam.c * dy) / dz;
    return true;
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
        sh.reach = std::hypot(sh.hx, sh.hy) + kEdge;
    }
    return shapes;
}

double lattice(std::uint64_t salt, std::int64_t i, std::int64_t j) {
    return 2.0 * unit(hash(salt, i, j)) - 1.0;
}

// Value noise in [-1, 1] with one lattice cell per unit, quintic interpolation.
double value_noise(std::uint64_t salt, double s, double t) {
    const double fs = std::floor(s), ft = std::floor(t);
    const auto i = static_cast<std::int64_t>(fs), j = static_cast<std::int64_t>(ft);
    auto fade = [](double x) { return x * x * x * (x * (x * 6 - 15) + 10); };
    const double a = fade(s - fs), b = fade(t - ft);
    const double top = lattice(salt, i, j) * (1 - a) + lattice(salt, i + 1, j) * a;
    const double bot = lattice(salt, i, j + 1) * (1 - a) + lattice(salt, i + 1, j + 1) * a;
    return top * (1 - b) + bot * b;
}

// The texture of one plane: value noise over four octaves under soft-edged discs and rotated
// rectangles. Shapes are cached per cell over the region a frame needs; cells outside it are
// generated on demand with the same result.
class Texture {
public:
    Texture(const SurfacePlane& plane, double s0, double t0, double s1, double t1) : plane_(plane) {
        if (!(s0 <= s1 && t0 <= t1)) return;
        i0_ = static_cast<std::int64_t>(std::floor(s0 / kCell)) - 1;
        j0_ = static_cast<std::int64_t>(std::floor(t0 / kCell)) - 1;
        ni_ = static_cast<std::int64_t>(std::floor(s1 / kCell)) + 2 - i0_;
        nj_ = static_cast<std::int64_t>(std::floor(t1 / kCell)) + 2 - j0_;
        if (ni_ * nj_ > 4000000) ni_ = nj_ = 0;  // absurd region: generate on demand
        cells_.resize(static_cast<std::size_t>(ni_ * nj_));
        for (std::int64_t j = 0; j < nj_; ++j)
            for (std::int64_t i = 0; i < ni_; ++i)
                cells_[j * ni_ + i] = cell_shapes(plane_.salt, i0_ + i, j0_ + j);
    }

    double eval(double s, double t) const {
        static const double kWave[] = {64, 32, 16, 8};
        static const double kAmp[] = {40, 24, 14, 8};
        double v = plane_.base_grey;
        for (int o = 0; o < 4; ++o)
            v += kAmp[o] * value_noise(plane_.salt + 101 + o, s / kWave[o], t / kWave[o]);
        const auto ci = static_cast<std::int64_t>(std::floor(s / kCell));
        const auto cj = static_cast<std::int64_t>(std::floor(t / kCell));
        std::vector<Shape> spare;
        for (std::int64_t j = cj - 1; j <= cj + 1; ++j) {  // global raster order of cells
            for (std::int64_t i = ci - 1; i <= ci + 1; ++i) {
                const std::vector<Shape>* shapes;
                if (i >= i0_ && i < i0_ + ni_ && j >= j0_ && j < j0_ + nj_) {
                    shapes = &cells_[(j - j0_) * ni_ + (i - i0_)];
                } else {
                    spare = cell_shapes(plane_.salt, i, j);
                    shapes = &spare;
                }
                for (const Shape& sh : *shapes) v = paint(sh, s, t, v);
            }
        }
        return v;
    }

private:
    static double paint(const Shape& sh, double s, double t, double v) {
        const double dx = s - sh.x, dy = t - sh.y;
        if (std::abs(dx) > sh.reach || std::abs(dy) > sh.reach) return v;
        double sd;  // signed distance to the outline, negative inside
        if (sh.disc) {
            sd = std::hypot(dx, dy) - sh.hx;
        } else {
            const double lx = sh.c * dx + sh.s * dy, ly = -sh.s * dx + sh.c * dy;
            sd = std::max(std::abs(lx) - sh.hx, std::abs(ly) - sh.hy);
        }
        const double alpha = std::clamp(0.5 - sd / kEdge, 0.0, 1.0);
        return v + alpha * (sh.grey - v);
    }

    SurfacePlane plane_;
    std::int64_t i0_ = 0, j0_ = 0, ni_ = 0, nj_ = 0;
    std::vector<std::vector<Shape>> cells_;
};

// Textures covering what the given cameras can see of each plane.
std::vector<Texture> make_textures(const std::vector<SurfacePlane>& planes,
                                   const std::vector<Camera>& cams, int w, int h) {
    std::vector<Texture> out;
    for (const SurfacePlane& pl : planes) {
        const double inf = std::numeric_limits<double>::infinity();
        double x0 = inf, y0 = inf, x1 = -inf, y1 = -inf;
        for (const Camera& cam : cams) {
            const double t = pl.z - cam.cz;
            if (t <= 0) continue;
            for (int k = 0; k < 4; ++k) {
                double dx, dy;
                ray(cam, (k & 1) ? w : -1.0, (k & 2) ? h : -1.0, dx, dy);
                x0 = std::min(x0, cam.cx + t * dx);
                x1 = std::max(x1, cam.cx + t * dx);
                y0 = std::min(y0, cam.cy + t * dy);
                y1 = std::max(y1, cam.cy + t * dy);
            }
        }
        if (pl.bounded) {
            x0 = std::max(x0, pl.x0), x1 = std::min(x1, pl.x1);
            y0 = std::max(y0, pl.y0), y1 = std::min(y1, pl.y1);
        }
        const double k = pl.tex_scale;
        out.emplace_back(pl, x0 * k, y0 * k, x1 * k, y1 * k);
    }
    return out;
}

void render_view(const std::vector<SurfacePlane>& planes, const std::vector<Texture>& tex,
                 const Camera& cam, Plane<float>& img, std::vector<Hit>* hits) {
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            const Hit hit = cast(planes, cam, x, y);
            const SurfacePlane& pl = planes[hit.plane];
            img.at(x, y) =
                static_cast<float>(tex[hit.plane].eval(hit.x * pl.tex_scale, hit.y * pl.tex_scale));
            if (hits) hits->push_back(hit);
        }
    }
}

// Brightness, blur, noise, quantisation and JPEG, in that order.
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
    for (std::size_t i = 0; i < img.data.size(); ++i)
        out.data[i] = static_cast<std::uint8_t>(std::clamp(std::lround(img.data[i]), 0L, 255L));
    if (p.jpeg_quality > 0) {
        cv::Mat m(out.height, out.width, CV_8U, out.data.data());
        std::vector<std::uint8_t> buf;
        cv::imencode(".jpg", m, buf, {cv::IMWRITE_JPEG_QUALITY, p.jpeg_quality});
        cv::Mat dec = cv::imdecode(buf, cv::IMREAD_GRAYSCALE);
        if (dec.rows != out.height || dec.cols != out.width || dec.type() != CV_8U)
            throw std::runtime_error("scene: JPEG round trip failed");
        for (int y = 0; y < out.height; ++y)
            std::copy(dec.ptr<std::uint8_t>(y), dec.ptr<std::uint8_t>(y) + out.width, out.row(y));
    }
    return out;
}

void require(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("scene: " + what);
}

}  // namespace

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

    const std::vector<SurfacePlane> planes = make_layout(p);
    for (int k = 0; k < p.frames; ++k) {
        const Camera cam = make_camera(p, k, false);
        const double depth = planes.front().z - cam.cz;
        const std::string at = " at frame " + std::to_string(k);
        require(std::isfinite(cam.f) && cam.f >= 1 && cam.f <= 1e7,
                "zoom takes the focal length outside 1..1e7 pixels" + at);
        require(depth > 0, "motion_z takes the camera past the nearest plane" + at);
        require(cam.f * p.baseline / depth <= kMaxDisparity,
                "motion_z/zoom bring the nearest plane above 128 px disparity" + at);
    }
}

SceneFrame SceneGenerator::render(int frame) const {
    const SceneParams& p = params_;
    if (frame < 0 || frame >= p.frames)
        throw std::out_of_range("scene: frame " + std::to_string(frame) + " outside 0.." +
                                std::to_string(p.frames - 1));
    const int w = p.width, h = p.height;
    const std::vector<SurfacePlane> planes = make_layout(p);
    const Camera left = make_camera(p, frame, false), right = make_camera(p, frame, true);
    const std::vector<Texture> tex = make_textures(planes, {left, right}, w, h);

    Plane<float> lf(w, h), rf(w, h);
    std::vector<Hit> hits;
    hits.reserve(static_cast<std::size_t>(w) * h);
    render_view(planes, tex, left, lf, &hits);
    render_view(planes, tex, right, rf, nullptr);

    const float nan = std::numeric_limits<float>::quiet_NaN();
    SceneFrame out;
    out.disparity = Plane<float>(w, h, nan);
    out.prev_x = Plane<float>(w, h, nan);
    out.prev_y = Plane<float>(w, h, nan);
    const Camera prev = make_camera(p, frame > 0 ? frame - 1 : 0, false);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const Hit& hit = hits[static_cast<std::size_t>(y) * w + x];
            const double z = planes[hit.plane].z;
            // Same depth for both cameras of the rectified rig, so the shift is f * B / depth.
            const double d = left.f * p.baseline / (z - left.cz);
            const double xr = x - d;
            if (xr >= 0 && cast(planes, right, xr, y).plane == hit.plane)
                out.disparity.at(x, y) = static_cast<float>(d);
            double u, v;
            if (frame > 0 && project(prev, hit.x, hit.y, z, u, v) && u >= 0 && u <= w - 1 &&
                v >= 0 && v <= h - 1 && cast(planes, prev, u, v).plane == hit.plane) {
                out.prev_x.at(x, y) = static_cast<float>(u);
                out.prev_y.at(x, y) = static_cast<float>(v);
            }
        }
    }
    out.left = degrade(lf, p, frame, 0);
    out.right = degrade(rf, p, frame, 1);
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
