#include "io/frame_source.hpp"

#include <sys/stat.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <list>
#include <map>
#include <stdexcept>
#include <utility>

#include "io/io.hpp"
#include "io/media.hpp"

namespace binofeat {
namespace {

std::string base_name(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string size_text(int w, int h) {
    return std::to_string(w) + "x" + std::to_string(h);
}

void check_request(const FrameSource& source, int camera, int n) {
    if (camera < 0 || camera >= source.cameras()) {
        throw std::out_of_range("frame source: camera " + std::to_string(camera) + " outside 0.." +
                                std::to_string(source.cameras() - 1));
    }
    if (n < 0) throw std::out_of_range("frame source: frame " + std::to_string(n) + " < 0");
}

class SceneSource final : public FrameSource {
  public:
    SceneSource(const SceneParams& p, int cameras) : gen_(longest(p, cameras)), cameras_(cameras) {}

    int width() const override { return gen_.params().width; }
    int height() const override { return gen_.params().height; }
    int cameras() const override { return cameras_; }

    const ImageU8& frame(int camera, int n) override {
        check_request(*this, camera, n);
        const int k = n % gen_.params().frames;
        auto it = std::find_if(cache_.begin(), cache_.end(),
                               [&](const Entry& e) { return e.frame == k; });
        if (it == cache_.end()) {
            SceneFrame f = gen_.render(k, false);
            cache_.push_front({k, std::move(f.left), std::move(f.right)});
            if (cache_.size() > kKeep) cache_.pop_back();
        } else {
            cache_.splice(cache_.begin(), cache_, it);  // most recently used first
        }
        return camera == 0 ? cache_.front().left : cache_.front().right;
    }

    bool has_frame(int n) override { return n >= 0; }
    int frame_key(int n) override { return n < 0 ? -1 : n % gen_.params().frames; }
    int next_visit(int n) override { return n < 0 ? -1 : n + gen_.params().frames; }

    std::string describe() const override {
        return "scene " + size_text(width(), height()) + " seed " +
               std::to_string(gen_.params().seed);
    }

  private:
    struct Entry {
        int frame;
        ImageU8 left, right;
    };
    static constexpr std::size_t kKeep = 4;

    static SceneParams longest(SceneParams p, int cameras) {
        if (cameras != 1 && cameras != 2) {
            throw std::invalid_argument("scene source: cameras must be 1 or 2, not " +
                                        std::to_string(cameras));
        }
        p.frames = std::max(p.frames, SceneGenerator::max_frames(p));
        return p;
    }

    SceneGenerator gen_;
    int cameras_;
    std::list<Entry> cache_;  // most recently used first; entries never move in memory
};

class FileSource final : public FrameSource {
  public:
    FileSource(const std::vector<std::string>& left, const std::vector<std::string>& right) {
        if (left.empty()) throw InputError("no input images");
        if (!right.empty() && right.size() != left.size()) {
            throw InputError(std::to_string(left.size()) + " left images but " +
                             std::to_string(right.size()) + " right image" +
                             (right.size() > 1 ? "s" : ""));
        }
        // Each distinct file is decoded once, the files side by side (oneTBB); a failure is
        // reported for the first file in order that fails, as reading them in turn would.
        std::map<std::string, std::size_t> index;
        std::vector<std::string> distinct;
        for (const auto* names : {&left, &right}) {
            for (const std::string& name : *names) {
                if (index.emplace(name, distinct.size()).second) distinct.push_back(name);
            }
        }
        std::vector<ImageU8> decoded(distinct.size());
        std::vector<std::exception_ptr> failed(distinct.size());
        tbb::parallel_for(std::size_t{0}, distinct.size(), [&](std::size_t i) {
            try {
                decoded[i] = load_grey(distinct[i]);
            } catch (...) {
                failed[i] = std::current_exception();
            }
        });
        for (int c = 0; c < (right.empty() ? 1 : 2); ++c) {
            for (const std::string& name : c == 0 ? left : right) {
                const std::size_t i = index.at(name);
                if (failed[i]) std::rethrow_exception(failed[i]);
                const ImageU8& img = decoded[i];
                if (!images_[0].empty() && (img.width != width() || img.height != height())) {
                    throw InputError("image '" + name + "' is " + size_text(img.width, img.height) +
                                     ", but '" + left[0] + "' is " + size_text(width(), height()));
                }
                images_[c].push_back(img);
            }
        }
        std::map<std::pair<std::string, std::string>, int> first_of;
        for (std::size_t i = 0; i < left.size(); ++i) {
            const auto names = std::make_pair(left[i], right.empty() ? std::string() : right[i]);
            keys_.push_back(first_of.emplace(names, static_cast<int>(i)).first->second);
        }
        auto first = [](const std::vector<std::string>& names) {
            return base_name(names[0]) + (names.size() > 1 ? ".." : "");
        };
        const std::string count = std::to_string(left.size());
        if (right.empty()) {
            describe_ = "files " + first(left) + " (" + count + ")";
        } else {
            describe_ = "files " + first(left) + " " + first(right) + " (" + count +
                        (left.size() > 1 ? " pairs)" : " pair)");
        }
    }

    int width() const override { return images_[0][0].width; }
    int height() const override { return images_[0][0].height; }
    int cameras() const override { return images_[1].empty() ? 1 : 2; }

    const ImageU8& frame(int camera, int n) override {
        check_request(*this, camera, n);
        const std::vector<ImageU8>& v = images_[camera];
        return v[static_cast<std::size_t>(n) % v.size()];
    }

    bool has_frame(int n) override {
        return n >= 0 && static_cast<std::size_t>(n) < images_[0].size();
    }
    int frame_key(int n) override {
        return n < 0 ? -1 : keys_[static_cast<std::size_t>(n) % keys_.size()];
    }
    int next_visit(int n) override {
        if (!has_frame(n)) return -1;
        for (std::size_t m = static_cast<std::size_t>(n) + 1; m < keys_.size(); ++m)
            if (keys_[m] == keys_[static_cast<std::size_t>(n)]) return static_cast<int>(m);
        return -1;
    }

    std::string describe() const override { return describe_; }

  private:
    std::vector<ImageU8> images_[2];
    std::vector<int> keys_;  // per pair: the first pair of the same files
    std::string describe_;
};

// Refuses what FFmpeg would open without being a video: an empty file, a directory, or a still
// image (which it reads as a one-frame video).
void check_video_file(const std::string& path) {
    if (access(path.c_str(), R_OK) != 0) {
        throw InputError("cannot read video '" + path + "': " + std::strerror(errno));
    }
    struct stat st {};
    const bool known = stat(path.c_str(), &st) == 0;
    if (known && S_ISDIR(st.st_mode))
        throw InputError("cannot read video '" + path + "': a directory");
    if (known && S_ISREG(st.st_mode) && st.st_size == 0)
        throw InputError("video '" + path + "' is empty");
    std::uint8_t head[12] = {};
    std::size_t n = 0;
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
        n = std::fread(head, 1, sizeof head, f);
        std::fclose(f);
    }
    if (const char* kind = image_format(head, n))
        throw InputError("video '" + path + "' is a " + kind + " image, not a video");
}

// One video file, decoded in order, by FFmpeg where OpenCV has it (no other backend is tried,
// so none prints its own complaints about a file it cannot read).
class VideoStream {
  public:
    explicit VideoStream(std::string path) : path_(std::move(path)) {
        quiet_libraries();
        check_video_file(path_);
        rewind();
    }

    const std::string& path() const { return path_; }
    // The index of the frame read() decodes next.
    int next() const { return next_; }

    // Reopens the file at its first frame.
    void rewind() {
        if (access(path_.c_str(), R_OK) != 0) {
            throw InputError("cannot read video '" + path_ + "': " + std::strerror(errno));
        }
        if (!decoder_) decoder_ = media().video();
        if (!decoder_->open(path_)) throw InputError("cannot open video '" + path_ + "'");
        declared_ = decoder_->declared_frames();
        next_ = 0;
    }

    // The frames the container declares (0: none), and the frames read before its end once
    // that was reached (-1 before).
    long declared() const { return declared_; }
    int ended_at() const { return ended_at_; }

    // Decodes the next frame as grey; false at the end of the video.
    bool read(ImageU8& out) {
        int channels = 0;
        switch (decoder_->read(out, channels)) {
            case VideoDecoder::Read::frame:
                ++next_;
                return true;
            case VideoDecoder::Read::end:
                if (ended_at_ < 0) ended_at_ = next_;
                return false;
            case VideoDecoder::Read::error:
                throw InputError("cannot decode frame " + std::to_string(next_) + " of video '" +
                                 path_ + "'");
            case VideoDecoder::Read::not_8_bit:
                throw InputError("video '" + path_ + "' does not have 8-bit samples");
            case VideoDecoder::Read::channels:
                break;
        }
        throw InputError("video '" + path_ + "' has " + std::to_string(channels) + " channels");
    }

  private:
    std::string path_;
    std::unique_ptr<VideoDecoder> decoder_;
    int next_ = 0;
    long declared_ = 0;
    int ended_at_ = -1;
};

class VideoSource final : public FrameSource {
  public:
    VideoSource(const std::string& left, const std::string& right, std::size_t cache_bytes) {
        streams_.push_back(std::make_unique<VideoStream>(left));
        if (!right.empty()) streams_.push_back(std::make_unique<VideoStream>(right));
        for (int c = 0; c < cameras(); ++c) {
            ImageU8 img;
            if (!streams_[c]->read(img)) {
                throw InputError("video '" + streams_[c]->path() + "' has no frames");
            }
            if (c == 0) {
                width_ = img.width;
                height_ = img.height;
                const std::size_t frame_bytes = static_cast<std::size_t>(width_) * height_;
                capacity_ = std::max<std::size_t>(8 * streams_.size(), cache_bytes / frame_bytes);
            }
            check_size(c, img);
            store(c, 0, std::move(img), true);
        }
    }

    int width() const override { return width_; }
    int height() const override { return height_; }
    int cameras() const override { return static_cast<int>(streams_.size()); }

    const ImageU8& frame(int camera, int n) override {
        check_request(*this, camera, n);
        return fetch(camera, resolve(n));
    }

    bool has_frame(int n) override {
        if (n < 0) return false;
        resolve(n);
        return length_ == 0 || n < length_;
    }
    int frame_key(int n) override { return n >= 0 && length_ > 0 ? n % length_ : -1; }

    std::vector<std::string> cut_short() const override {
        std::vector<std::string> out;
        for (const auto& s : streams_)
            if (s->ended_at() >= 0 && s->declared() > s->ended_at())
                out.push_back("video '" + s->path() + "' ends after " +
                              std::to_string(s->ended_at()) + " of the " +
                              std::to_string(s->declared()) + " frames its header declares");
        return out;
    }

    std::string describe() const override {
        std::string s = "video " + base_name(streams_[0]->path());
        if (streams_.size() > 1) s += " " + base_name(streams_[1]->path());
        return s;
    }

  private:
    struct Cached {
        ImageU8 image;
        std::uint64_t used;  // 0 for frames decoded on the way to another
    };

    void check_size(int c, const ImageU8& img) const {
        if (img.width != width_ || img.height != height_) {
            throw InputError("video '" + streams_[c]->path() + "' is " +
                             size_text(img.width, img.height) + ", but '" + streams_[0]->path() +
                             "' is " + size_text(width_, height_));
        }
    }

    // The frame of the sequence that request n shows. Until the end of the shorter video has
    // been decoded, the videos are decoded in step up to frame n.
    int resolve(int n) {
        if (length_ > 0) return n % length_;
        bool all = true;
        for (int c = 0; c < cameras(); ++c) {
            VideoStream& s = *streams_[c];
            while (ends_[c] < 0 && s.next() <= n && cache_[c].count(n) == 0) {
                const int index = s.next();
                ImageU8 img;
                if (!s.read(img)) {
                    ends_[c] = index;
                    break;
                }
                check_size(c, img);
                store(c, index, std::move(img), index == n);
            }
            if (ends_[c] >= 0 && ends_[c] <= n) all = false;
        }
        if (all) return n;
        length_ = std::numeric_limits<int>::max();
        for (int c = 0; c < cameras(); ++c)
            if (ends_[c] >= 0) length_ = std::min(length_, ends_[c]);
        return n % length_;
    }

    // Frame k (< the video's length) of camera c, decoded anew from the start if it was dropped.
    const ImageU8& fetch(int c, int k) {
        auto it = cache_[c].find(k);
        if (it != cache_[c].end()) {
            it->second.used = ++clock_;
            return it->second.image;
        }
        VideoStream& s = *streams_[c];
        if (s.next() > k) s.rewind();
        for (;;) {
            const int index = s.next();
            ImageU8 img;
            if (!s.read(img)) {
                throw InputError("video '" + s.path() + "' ended at frame " +
                                 std::to_string(index) + " on a second reading");
            }
            check_size(c, img);
            if (index == k) return store(c, index, std::move(img), true);
            store(c, index, std::move(img), false);
        }
    }

    // Keeps frame `index` of camera c. A wanted frame drops the least recently used ones beyond
    // the capacity; others are kept only while there is room.
    const ImageU8& store(int c, int index, ImageU8 img, bool wanted) {
        auto it = cache_[c].find(index);
        if (it == cache_[c].end()) {
            if (!wanted && cached_ >= capacity_) return scratch_ = std::move(img);
            while (wanted && cached_ >= capacity_ && cached_ > 0) drop_least_recent();
            it = cache_[c].emplace(index, Cached{std::move(img), 0}).first;
            ++cached_;
        }
        if (wanted) it->second.used = ++clock_;
        return it->second.image;
    }

    void drop_least_recent() {
        int best_c = -1;
        std::map<int, Cached>::iterator best;
        for (int c = 0; c < cameras(); ++c) {
            for (auto it = cache_[c].begin(); it != cache_[c].end(); ++it) {
                if (best_c < 0 || it->second.used < best->second.used) {
                    best_c = c;
                    best = it;
                }
            }
        }
        if (best_c < 0) return;
        cache_[best_c].erase(best);
        --cached_;
    }

    std::vector<std::unique_ptr<VideoStream>> streams_;
    int width_ = 0, height_ = 0;
    int ends_[2] = {-1, -1};  // frames in each video, once its end has been decoded
    int length_ = 0;          // frames in the sequence, once known
    std::map<int, Cached> cache_[2];
    std::size_t cached_ = 0, capacity_ = 0;  // frames
    std::uint64_t clock_ = 0;
    ImageU8 scratch_;  // a frame decoded on the way and not kept
};

}  // namespace

std::unique_ptr<FrameSource> make_scene_source(const SceneParams& p, int cameras) {
    return std::make_unique<SceneSource>(p, cameras);
}

std::unique_ptr<FrameSource> make_file_source(const std::vector<std::string>& left,
                                              const std::vector<std::string>& right) {
    return std::make_unique<FileSource>(left, right);
}

std::unique_ptr<FrameSource> make_video_source(const std::string& left, const std::string& right,
                                               std::size_t cache_bytes) {
    return std::make_unique<VideoSource>(left, right, cache_bytes);
}

}  // namespace binofeat
