// Image files in: strict decoding to 8-bit grey, and the libraries' own logging kept off stderr.
// Included by io.hpp, which declares InputError.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "algorithm/image.hpp"

namespace binofeat {

// The largest image decode_grey accepts unless told otherwise: 16384 x 16384 pixels (256 MiB as
// grey). Any shape is allowed up to that many pixels.
constexpr std::uint64_t kMaxImagePixels = std::uint64_t{16384} * 16384;

// Reads an image file as 8-bit grey: decode_grey() on the file's bytes. Throws InputError for a
// missing, unreadable, empty or non-regular file, and as decode_grey does.
ImageU8 load_grey(const std::string& path);

// Decodes an image held in memory as 8-bit grey; `name` (the file) is used in messages. The
// pixels are those of cv::imdecode(..., IMREAD_GRAYSCALE), which equal cv::imread's for the same
// file, bit for bit (colour is converted by the codec: libjpeg's own grey output for JPEG,
// libpng's rgb_to_gray with OpenCV's weights for PNG, cvtColor for the rest; EXIF orientation
// applied). JPEG and PNG streams are first decoded strictly with libjpeg and libpng directly:
// every libjpeg or libpng warning is an error, as is a CRC error in any chunk, data missing
// before the end of the image (JPEG EOI, PNG IEND) and anything after the image data that
// libpng complains about. So a truncated or corrupt file is an InputError
// ("image 'x.jpg' is truncated or corrupt: <the library's message>"), never a partial image, and
// nothing is printed. BMP, TIFF, PNM and WebP are decoded by OpenCV alone; other formats are
// refused (image_format), among them those Debian's OpenCV hands to GDCM (DICOM) or GDAL, which
// abort the process or print on bad input. Images of more than max_pixels
// pixels are refused (JPEG and PNG from their headers, before any pixel is decoded). Every
// message is one line and names the file. Callable from several threads at once (the OpenCV step
// runs one at a time).
ImageU8 decode_grey(const std::uint8_t* data, std::size_t size, const std::string& name,
                    std::uint64_t max_pixels = kMaxImagePixels);

// The still-image format a file's first bytes name, among those decode_grey reads: "JPEG", "PNG",
// "BMP", "TIFF", "PNM" (PBM, PGM, PPM, PAM) or "WebP"; nullptr for anything else.
const char* image_format(const std::uint8_t* data, std::size_t size);

// Keeps OpenCV's log (and FFmpeg's, through OpenCV's videoio) off stderr, and bounds the image
// size OpenCV's own decoders accept to kMaxImagePixels. Takes effect once per process, before
// the libraries first read their settings; environment variables the user has set
// (OPENCV_FFMPEG_LOGLEVEL, OPENCV_IO_MAX_IMAGE_PIXELS) are kept. decode_grey, load_grey, the
// video source and the calibration loader call it; calling it again does nothing.
void quiet_libraries();

}  // namespace binofeat
