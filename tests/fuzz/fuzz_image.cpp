// libFuzzer target: image bytes through decode_grey (the strict JPEG and PNG checks, then
// OpenCV's decoders for every format), with images limited to 2048 x 2048 pixels so that an
// input claiming a huge image costs no more than a real one. Bad input must end in an
// InputError; anything else escaping, or a sanitizer report, is a bug.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/io.hpp"

namespace {
constexpr std::uint64_t kFuzzMaxPixels = 2048 * 2048;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace binofeat;
    // The same bound for the formats OpenCV decodes alone, set before it first reads it.
    static const bool limited =
        setenv("OPENCV_IO_MAX_IMAGE_PIXELS", std::to_string(kFuzzMaxPixels).c_str(), 1) == 0;
    (void)limited;
    try {
        const ImageU8 img = decode_grey(data, size, "fuzz.img", kFuzzMaxPixels);
        if (img.data.size() != static_cast<std::size_t>(img.width) * img.height) std::abort();
    } catch (const InputError&) {
    }
    return 0;
}
