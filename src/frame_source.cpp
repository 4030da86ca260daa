#include "frame_source.hpp"

#include <map>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "io.hpp"

namespace binofeat {
namespace {

class SceneSource final : public FrameSource {
public:
    SceneSource(const SceneParams& p, int cameras) : gen_(p), cameras_(cameras) {}
    int width() const override { return gen_.params().width; }
    int height() const override { return gen_.params().height; }
    int cameras() const override { return cameras_; }
    const ImageU8& frame(int camera, int n) override {
        const int k = n % gen_.params().frames;
        auto it = cache_.find(k);
        if (it == cache_.end()) {
            if (cache_.size() > 8) cache_.erase(cache_.begin());
            SceneFrame f = gen_.render(k);
            it = cache_.emplace(k, std::make_pair(std::move(f.left), std::move(f.right))).first;
        }
        return camera ? it->second.second : it->second.first;
    }
    std::string describe() const override {
        return "scene " + std::to_string(width()) + "x" + std::to_string(height()) + " seed " +
               std::to_string(gen_.params().seed);
    }

private:
    SceneGenerator gen_;
    int cameras_;
    std::map<int, std::pair<ImageU8, ImageU8>> cache_;
};

class FileSource final : public FrameSource {
public:
    FileSource(const std::vector<std::string>& left, const std::vector<std::string>& right) {
        if (left.empty()) throw InputError("no input images");
        if (!right.empty() && right.size() != left.size()) {
            throw InputError(std::to_string(left.size()) + " left images but " +
                             std::to_string(right.size()) + " right images");
        }
        for (const auto& f : left) images_[0].push_back(load_grey(f));
        for (const auto& f : right) images_[1].push_back(load_grey(f));
        for (int c = 0; c < 2; ++c) {
            const auto& names = c ? right : left;
            for (std::size_t i = 0; i < images_[c].size(); ++i) {
                const ImageU8& img = images_[c][i];
                if (img.width != width() || img.height != height()) {
                    throw InputError("image '" + names[i] + "' is " + std::to_string(img.width) + "x" +
                                     std::to_string(img.height) + ", but '" + left[0] + "' is " +
                                     std::to_string(width()) + "x" + std::to_string(height()));
                }
            }
        }
        desc_ = "files " + left[0] + (left.size() > 1 ? " .. (" + std::to_string(left.size()) + ")" : "");
    }
    int width() const override { return images_[0][0].width; }
    int height() const override { return images_[0][0].height; }
    int cameras() const override { return images_[1].empty() ? 1 : 2; }
    const ImageU8& frame(int camera, int n) override {
        const auto& v = images_[camera];
        return v[static_cast<std::size_t>(n) % v.size()];
    }
    std::string describe() const override { return desc_; }

private:
    std::vector<ImageU8> images_[2];
    std::string desc_;
};

class VideoSource final : public FrameSource {
public:
    VideoSource(const std::string& left, const std::string& right) {
        names_[0] = left;
        names_[1] = right;
        for (int c = 0; c < (right.empty() ? 1 : 2); ++c) {
            cv::VideoCapture cap(names_[c]);
            if (!cap.isOpened()) throw InputError("cannot open video '" + names_[c] + "'");
            cv::Mat m, g;
            while (cap.read(m)) {
                if (m.channels() > 1) {
                    cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
                } else {
                    g = m;
                }
                ImageU8 img(g.cols, g.rows);
                for (int y = 0; y < g.rows; ++y) std::copy_n(g.ptr<std::uint8_t>(y), g.cols, img.row(y));
                frames_[c].push_back(std::move(img));
            }
            if (frames_[c].empty()) throw InputError("video '" + names_[c] + "' has no frames");
        }
        if (!right.empty() && (frames_[1][0].width != width() || frames_[1][0].height != height())) {
            throw InputError("videos '" + left + "' and '" + right + "' differ in size");
        }
    }
    int width() const override { return frames_[0][0].width; }
    int height() const override { return frames_[0][0].height; }
    int cameras() const override { return frames_[1].empty() ? 1 : 2; }
    const ImageU8& frame(int camera, int n) override {
        const auto& v = frames_[camera];
        return v[static_cast<std::size_t>(n) % v.size()];
    }
    std::string describe() const override { return "video " + names_[0] + (names_[1].empty() ? "" : " " + names_[1]); }

private:
    std::string names_[2];
    std::vector<ImageU8> frames_[2];
};

}  // namespace

std::unique_ptr<FrameSource> make_scene_source(const SceneParams& p, int cameras) {
    return std::make_unique<SceneSource>(p, cameras);
}
std::unique_ptr<FrameSource> make_file_source(const std::vector<std::string>& left,
                                              const std::vector<std::string>& right) {
    return std::make_unique<FileSource>(left, right);
}
std::unique_ptr<FrameSource> make_video_source(const std::string& left, const std::string& right) {
    return std::make_unique<VideoSource>(left, right);
}

}  // namespace binofeat
