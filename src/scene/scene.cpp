// SceneGenerator's public entry points: the parameter and feasibility checks (max_frames), a
// frame's rendering from plan to bytes with the degradations (brightness, blur, noise, JPEG), and
// apply_homography. The layout and planning are in layout.cpp, the textures in texture.cpp, ray
// casting in render.cpp and the ground truth in ground_truth.cpp.
#include "scene/scene.hpp"

#include <jpeglib.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/geometry.hpp"
#include "scene/scene_impl.hpp"

namespace binofeat {
namespace scene_detail {
namespace {

constexpr double kMaxDisparity = 128.0;
constexpr int kMaxFrames = 1000000;

// The JPEG degradation with libjpeg itself, as OpenCV's imencode(".jpg", IMWRITE_JPEG_QUALITY) and
// imdecode(IMREAD_GRAYSCALE) call it for a grey image (the library's defaults, baseline
// quantisation tables scaled to `quality`), so the pixels are the same without loading OpenCV's
// codecs. libjpeg reports errors by longjmp: no object with a destructor lives between setjmp and
// the library's calls.
struct JpegError {
    jpeg_error_mgr manager;
    std::jmp_buf jump;
};

[[noreturn]] void jpeg_fail(j_common_ptr info) {
    std::longjmp(reinterpret_cast<JpegError*>(info->err)->jump, 1);
}

// Returns false if libjpeg failed; `buffer` (malloc'ed by libjpeg) is freed by the caller.
bool jpeg_encode(const ImageU8& img, int quality, unsigned char** buffer, unsigned long* size) {
    jpeg_compress_struct info;
    JpegError error;
    info.err = jpeg_std_error(&error.manager);
    error.manager.error_exit = jpeg_fail;
    if (setjmp(error.jump)) {
        jpeg_destroy_compress(&info);
        return false;
    }
    jpeg_create_compress(&info);
    jpeg_mem_dest(&info, buffer, size);
    info.image_width = static_cast<JDIMENSION>(img.width);
    info.image_height = static_cast<JDIMENSION>(img.height);
    info.input_components = 1;
    info.in_color_space = JCS_GRAYSCALE;
    jpeg_set_defaults(&info);
    jpeg_set_quality(&info, quality, TRUE);
    jpeg_start_compress(&info, TRUE);
    while (info.next_scanline < info.image_height) {
        JSAMPROW row = const_cast<JSAMPROW>(img.row(static_cast<int>(info.next_scanline)));
        jpeg_write_scanlines(&info, &row, 1);
    }
    jpeg_finish_compress(&info);
    jpeg_destroy_compress(&info);
    return true;
}

bool jpeg_decode(const unsigned char* buffer, unsigned long size, ImageU8& img) {
    jpeg_decompress_struct info;
    JpegError error;
    info.err = jpeg_std_error(&error.manager);
    error.manager.error_exit = jpeg_fail;
    if (setjmp(error.jump)) {
        jpeg_destroy_decompress(&info);
        return false;
    }
    jpeg_create_decompress(&info);
    jpeg_mem_src(&info, buffer, size);
    jpeg_read_header(&info, TRUE);
    info.out_color_space = JCS_GRAYSCALE;
    jpeg_start_decompress(&info);
    if (info.output_width != static_cast<JDIMENSION>(img.width) ||
        info.output_height != static_cast<JDIMENSION>(img.height) || info.output_components != 1) {
        jpeg_destroy_decompress(&info);
        return false;
    }
    while (info.output_scanline < info.output_height) {
        JSAMPROW row = img.row(static_cast<int>(info.output_scanline));
        jpeg_read_scanlines(&info, &row, 1);
    }
    jpeg_finish_decompress(&info);
    jpeg_destroy_decompress(&info);
    return true;
}

void jpeg_round_trip(ImageU8& img, int quality) {
    // Our buffer, large enough for any grey image's stream in practice; should it not be,
    // libjpeg moves the stream into one of its own, which `buffer` then names once the encoding
    // has finished (so a failure leaves `buffer` at ours, never at a block libjpeg freed).
    const unsigned long initial = static_cast<unsigned long>(img.data.size()) + 65536;
    auto* const ours = static_cast<unsigned char*>(std::malloc(initial));
    unsigned char* buffer = ours;
    unsigned long size = initial;
    bool ok = ours != nullptr && jpeg_encode(img, quality, &buffer, &size);
    ok = ok && jpeg_decode(buffer, size, img);
    if (buffer != ours) std::free(buffer);
    std::free(ours);
    if (!ok) throw std::runtime_error("scene: JPEG round trip failed");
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
    // Without zoom and motion in z every frame is frame 0 here: it decides for all.
    const bool still = p.zoom == 1.0 && p.motion_z == 0.0;
    for (int k = 0; k < count; ++k) {
        if (still && k == 1) return count;
        const double f = camera_focal(p, k), depth = nearest - camera_depth(p, k);
        const char* problem = nullptr;
        if (!(std::isfinite(f) && f >= 1 && f <= 1e7)) {
            problem = "zoom takes the focal length outside 1..1e7 pixels";
        } else if (!(depth > 0)) {
            problem = "motion_z takes the camera past the nearest plane";
        } else if (!(f * p.baseline / depth <= kMaxDisparity)) {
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
}  // namespace scene_detail

using namespace scene_detail;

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
    // The two views side by side (oneTBB; isolated, so that a waiting thread takes no other task
    // of its arena): each writes only its own image, so the bytes do not depend on the threads.
    auto view = [&](int v) {
        const Camera& cam = v == 0 ? left : right;
        ImageU8& image = v == 0 ? out.left : out.right;
        GroundTruth* view_truth = v == 0 ? truth : nullptr;
        if (p.blur_sigma > 0 || p.noise_sigma > 0) {
            Plane<float> f(w, h);
            render_view(planes, plan, cam, w, h, {&f, nullptr, 0.0f}, view_truth);
            image = degrade(f, p, frame, v);
        } else {
            image = ImageU8(w, h);
            render_view(planes, plan, cam, w, h,
                        {nullptr, &image, static_cast<float>(frame * p.brightness_step)},
                        view_truth);
        }
        if (p.jpeg_quality > 0) jpeg_round_trip(image, p.jpeg_quality);
    };
    tbb::this_task_arena::isolate(
        [&] { tbb::parallel_invoke([&] { view(0); }, [&] { view(1); }); });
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
