// libbinofeat_media.so: the Media of media.hpp with OpenCV's imgcodecs and videoio.
#include <cstring>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>
#include <sstream>

#include "io/media.hpp"

namespace binofeat {
namespace {

ImageU8 to_image(const cv::Mat& m) {
    ImageU8 img(m.cols, m.rows);
    for (int y = 0; y < m.rows; ++y)
        std::memcpy(img.row(y), m.ptr<std::uint8_t>(y), static_cast<std::size_t>(m.cols));
    return img;
}

class OpenCvVideo final : public VideoDecoder {
  public:
    bool open(const std::string& path) override {
        cap_.release();
        try {
            const int backend =
                cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
            return cap_.open(path, backend) && cap_.isOpened();
        } catch (const cv::Exception&) {
            return false;
        }
    }

    Read read(ImageU8& grey, int& channels) override {
        bool ok = false;
        try {
            ok = cap_.read(frame_);
        } catch (const cv::Exception&) {
            return Read::error;
        }
        if (!ok || frame_.empty()) return Read::end;
        if (frame_.depth() != CV_8U) return Read::not_8_bit;
        const cv::Mat* m = &frame_;
        if (frame_.channels() == 3) {
            cv::cvtColor(frame_, grey_, cv::COLOR_BGR2GRAY);
            m = &grey_;
        } else if (frame_.channels() == 4) {
            cv::cvtColor(frame_, grey_, cv::COLOR_BGRA2GRAY);
            m = &grey_;
        } else if (frame_.channels() != 1) {
            channels = frame_.channels();
            return Read::channels;
        }
        grey = to_image(*m);
        return Read::frame;
    }

    long declared_frames() override {
        try {
            const double n = cap_.get(cv::CAP_PROP_FRAME_COUNT);
            return n > 0 && n < 1e12 ? static_cast<long>(n) : 0;
        } catch (const cv::Exception&) {
            return 0;
        }
    }

  private:
    cv::VideoCapture cap_;
    cv::Mat frame_, grey_;
};

class OpenCvMedia final : public Media {
  public:
    bool decode_grey(const std::uint8_t* data, std::size_t size, ImageU8& out, std::string& reason,
                     bool& not_8_bit) const override {
        cv::Mat m;
        try {
            const cv::Mat buffer(1, static_cast<int>(size), CV_8U, const_cast<std::uint8_t*>(data));
            m = cv::imdecode(buffer, cv::IMREAD_GRAYSCALE);
        } catch (const cv::Exception& e) {
            reason = e.err;
            return false;
        }
        if (m.empty()) return false;
        if (m.type() != CV_8UC1) {
            not_8_bit = true;
            return false;
        }
        out = to_image(m);
        return true;
    }

    std::unique_ptr<VideoDecoder> video() const override { return std::make_unique<OpenCvVideo>(); }
};

}  // namespace
}  // namespace binofeat

extern "C" __attribute__((visibility("default"))) const binofeat::Media* binofeat_media() {
    static const binofeat::OpenCvMedia media;
    return &media;
}
