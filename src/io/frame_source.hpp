// Camera frames for the simulator: a synthetic scene, image files or videos, all as 8-bit grey.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "algorithm/image.hpp"
#include "scene/scene.hpp"

namespace binofeat {

// Supplies camera frames to the simulator: frame n of camera 0 (left) or 1 (right), 8-bit grey,
// all of one size. A source holds a sequence of some length and loops over it, so any n >= 0 is
// valid (frame n is frame n % length). The reference frame() returns stays valid at least until
// frame() has been asked for four other frame numbers. frame() throws InputError (src/io.hpp) on
// a read problem and std::out_of_range for a camera outside 0..cameras()-1 or a negative n. Not
// thread-safe.
class FrameSource {
  public:
    virtual ~FrameSource() = default;
    virtual int width() const = 0;
    virtual int height() const = 0;
    virtual int cameras() const = 0;  // 1 (monocular) or 2
    virtual const ImageU8& frame(int camera, int n) = 0;
    // Whether the input holds a frame n of its own (n below its length), so that a camera that
    // shows each input once knows where the input ends. A generated scene never ends.
    virtual bool has_frame(int n) = 0;
    // A name for frame n's images where the source knows which frames repeat: two frames with
    // the same key (>= 0) have the same images (a scene's frame n % length, a file pair listed
    // twice, a video's frame once its length is known). -1: not known. Ask after has_frame(n).
    virtual int frame_key(int /*n*/) { return -1; }
    // The next frame after n with frame n's key (the same images), or -1: none, or not known.
    // Ask after has_frame(n). A reader keeps what it worked out for a frame only for this.
    virtual int next_visit(int /*n*/) { return -1; }
    // The inputs that ended before their own header said they would (a video cut short), one
    // line each naming the file, the frames read and the frames declared. Known once the end
    // has been read; empty for a source that cannot tell.
    virtual std::vector<std::string> cut_short() const { return {}; }
    // One line, e.g. "scene 640x480 seed 1", "files left01.jpg.. (14)", "video vtest.avi".
    virtual std::string describe() const = 0;
};

// Renders SceneGenerator frames on demand (images only, no ground truth) and keeps the last four.
// p.frames does not bound the sequence (the simulator decides how many frames it runs): the
// source uses the longest sequence the motion and zoom allow, L = SceneGenerator::max_frames(p)
// (1000000 without motion_z or zoom, 14 with the defaults' motion_z), and frame n is scene frame
// n % L, so the camera jumps back to its start instead of running into the scene. p.frames must
// still be possible. cameras must be 1 or 2; a monocular source shows the left view. Throws
// std::invalid_argument for impossible parameters.
std::unique_ptr<FrameSource> make_scene_source(const SceneParams& p, int cameras);

// Loads all files up front with load_grey(). `right` empty means monocular; otherwise it must hold
// as many files as `left`, image i of each forming pair i. Throws InputError for no files,
// unequal counts, an unreadable file, or an image whose size differs from the first (naming it).
std::unique_ptr<FrameSource> make_file_source(const std::vector<std::string>& left,
                                              const std::vector<std::string>& right);

// Reads videos with cv::VideoCapture (the FFmpeg backend where OpenCV has it, no other backend
// tried), converted to grey; `right` empty means monocular. Frames are decoded on demand, in
// order, both videos in step; decoded frames are kept up to `cache_bytes` in all (at least eight
// per video; the default holds e.g. all 795 frames of OpenCV's vtest.avi), beyond which the least
// recently used are dropped and, if needed again, decoded anew from the start. The length is that
// of the shorter video, known once its end has been decoded. Throws InputError, one line naming
// the file, if a file is empty, a directory, a still image (PNG, JPEG, BMP, TIFF, PNM or WebP by
// its first bytes, which FFmpeg would otherwise read as a one-frame video), cannot be opened, has
// no frames, or the two differ in size. OpenCV's and FFmpeg's own messages are kept off stderr
// (quiet_libraries(), image_io.hpp).
constexpr std::size_t kVideoCacheBytes = std::size_t{512} << 20;
std::unique_ptr<FrameSource> make_video_source(const std::string& left, const std::string& right,
                                               std::size_t cache_bytes = kVideoCacheBytes);

}  // namespace binofeat
