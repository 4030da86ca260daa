// OpenCV's image decoders and video reader behind a plugin (libbinofeat_media.so, built beside
// the programs) that is loaded when a program first decodes an image file libjpeg alone cannot
// (image_io.cpp: a PNG, a CMYK or EXIF JPEG, ...) or opens a video.
// OpenCV's imgcodecs and videoio bring in some 220 shared libraries (GDAL, GDCM, FFmpeg,
// GStreamer, ...), whose loading and start-up cost a program about a quarter of a second; a run
// on the built-in scene never loads them. The plugin holds only the OpenCV calls: the checks
// and messages stay with their callers (image_io.cpp, frame_source.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "algorithm/image.hpp"

namespace binofeat {

// One video file through cv::VideoCapture (FFmpeg where OpenCV has it, no other backend).
class VideoDecoder {
  public:
    virtual ~VideoDecoder() = default;
    // Opens (or reopens, at the first frame) `path`; false if OpenCV cannot.
    virtual bool open(const std::string& path) = 0;
    enum class Read { frame, end, error, not_8_bit, channels };
    // Decodes the next frame into `grey` (BGR and BGRA converted with cvtColor). `channels` is
    // set for Read::channels.
    virtual Read read(ImageU8& grey, int& channels) = 0;
    // The frame count the container declares (OpenCV's CAP_PROP_FRAME_COUNT: the header's, or
    // duration x rate where it has none); 0 if it declares none.
    virtual long declared_frames() = 0;
};

class Media {
  public:
    virtual ~Media() = default;
    // cv::imdecode(..., IMREAD_GRAYSCALE) of the bytes into `out`. False if OpenCV returned no
    // image or threw (then `reason` holds its message, one line, and `out` is empty), or if the
    // result is not 8-bit grey (`reason` empty, `not_8_bit` set).
    virtual bool decode_grey(const std::uint8_t* data, std::size_t size, ImageU8& out,
                             std::string& reason, bool& not_8_bit) const = 0;
    virtual std::unique_ptr<VideoDecoder> video() const = 0;
};

// The plugin, loaded on the first call: libbinofeat_media.so from the running program's folder,
// else wherever the dynamic loader finds it. Throws InputError (io.hpp) naming the plugin and
// the loader's message if it cannot be loaded. Thread-safe.
const Media& media();

// The name the plugin exports: a function returning its Media, which lives as long as the process.
extern "C" {
using MediaEntry = const Media* (*)();
}
constexpr const char* kMediaEntry = "binofeat_media";
constexpr const char* kMediaLibrary = "libbinofeat_media.so";

}  // namespace binofeat
