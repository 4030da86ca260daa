#pragma once
#include <memory>
#include <string>
#include <vector>
#include "image.hpp"
#include "scene.hpp"
namespace binofeat {
class FrameSource { public: virtual ~FrameSource() = default; virtual int width() const = 0; virtual int height() const = 0; virtual int cameras() const = 0; virtual const ImageU8& frame(int camera, int n) = 0; virtual std::string describe() const = 0; };
std::unique_ptr<FrameSource> make_scene_source(const SceneParams& p, int cameras);
std::unique_ptr<FrameSource> make_file_source(const std::vector<std::string>& left, const std::vector<std::string>& right);
std::unique_ptr<FrameSource> make_video_source(const std::string& left, const std::string& right);
}
