// libFuzzer target: a stereo calibration file (OpenCV FileStorage YAML, XML or JSON) through
// stereo_maps_from_text at 160x120, checks and map included. Bad input must end in an
// InputError; anything else escaping, or a sanitizer report, is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

#include "io/calibration.hpp"
#include "io/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace binofeat;
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const StereoMaps maps = stereo_maps_from_text(text, "fuzz.yml", 160, 120);
        (void)maps.left.max_row_span();
        (void)maps.right.max_lookahead();
    } catch (const InputError&) {
    }
    return 0;
}
