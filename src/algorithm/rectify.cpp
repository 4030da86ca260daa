#include "algorithm/rectify.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace binofeat {

namespace {

void check_geometry(int width, int height, int frac_bits) {
    if (width < 0 || height < 0) {
        throw std::invalid_argument("RectifyMap: negative size " + std::to_string(width) + "x" +
                                    std::to_string(height));
    }
    if (frac_bits < 0 || frac_bits > RectifyMap::kMaxFracBits) {
        throw std::invalid_argument("RectifyMap: frac_bits " + std::to_string(frac_bits) +
                                    " outside 0.." + std::to_string(RectifyMap::kMaxFracBits));
    }
}

std::int32_t quantise(float v, int frac_bits) {
    const double q = std::floor(static_cast<double>(v) * (1 << frac_bits) + 0.5);
    // Anything not representable is outside anyway.
    if (!(q >= 0.0) || q > 2147483647.0) return RectifyMap::kOutside;
    return static_cast<std::int32_t>(q);
}

}  // namespace

RectifyMap RectifyMap::identity(int width, int height, int frac_bits) {
    check_geometry(width, height, frac_bits);
    RectifyMap m;
    m.width = width;
    m.height = height;
    m.frac_bits = frac_bits;
    const std::size_t n = static_cast<std::size_t>(width) * height;
    m.src_x.resize(n);
    m.src_y.resize(n);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * width + x;
            m.src_x[i] = static_cast<std::int32_t>(x) << frac_bits;
            m.src_y[i] = static_cast<std::int32_t>(y) << frac_bits;
        }
    }
    return m;
}

RectifyMap RectifyMap::from_float(int width, int height, const float* map_x, const float* map_y,
                                  int frac_bits) {
    check_geometry(width, height, frac_bits);
    RectifyMap m;
    m.width = width;
    m.height = height;
    m.frac_bits = frac_bits;
    const std::size_t n = static_cast<std::size_t>(width) * height;
    m.src_x.resize(n);
    m.src_y.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        m.src_x[i] = quantise(map_x[i], frac_bits);
        m.src_y[i] = quantise(map_y[i], frac_bits);
    }
    return m;
}

bool RectifyMap::is_identity() const {
    const std::size_t n = static_cast<std::size_t>(width) * height;
    if (src_x.size() != n || src_y.size() != n) return false;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * width + x;
            if (src_x[i] != (static_cast<std::int32_t>(x) << frac_bits) ||
                src_y[i] != (static_cast<std::int32_t>(y) << frac_bits)) {
                return false;
            }
        }
    }
    return true;
}

bool RectifyMap::inside(std::size_t i) const {
    const std::int64_t max_x = static_cast<std::int64_t>(width - 1) << frac_bits;
    const std::int64_t max_y = static_cast<std::int64_t>(height - 1) << frac_bits;
    return src_x[i] >= 0 && src_y[i] >= 0 && src_x[i] <= max_x && src_y[i] <= max_y;
}

std::pair<int, int> RectifyMap::source_rows(int y) const {
    int first = height;
    int last = -1;
    const std::int32_t frac_mask = (std::int32_t{1} << frac_bits) - 1;
    const std::size_t base = static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x) {
        const std::size_t i = base + x;
        if (!inside(i)) continue;
        const int y0 = src_y[i] >> frac_bits;
        const int y1 = (src_y[i] & frac_mask) != 0 ? y0 + 1 : y0;
        first = std::min(first, y0);
        last = std::max(last, y1);
    }
    if (last < 0) return {0, -1};
    return {first, last};
}

int RectifyMap::max_row_span() const {
    int span = 0;
    for (int y = 0; y < height; ++y) {
        const auto rows = source_rows(y);
        span = std::max(span, rows.second - rows.first + 1);
    }
    return span;
}

int RectifyMap::max_lookahead() const {
    int ahead = 0;
    bool any = false;
    for (int y = 0; y < height; ++y) {
        const auto rows = source_rows(y);
        if (rows.second < rows.first) continue;
        ahead = any ? std::max(ahead, rows.second - y) : rows.second - y;
        any = true;
    }
    return ahead;
}

void remap_row(const ImageU8& src, const RectifyMap& map, int y, std::uint8_t* out) {
    if (src.width != map.width || src.height != map.height) {
        throw std::invalid_argument("remap: source " + std::to_string(src.width) + "x" +
                                    std::to_string(src.height) + " but map " +
                                    std::to_string(map.width) + "x" + std::to_string(map.height));
    }
    const std::size_t n = static_cast<std::size_t>(map.width) * map.height;
    if (map.src_x.size() != n || map.src_y.size() != n) {
        throw std::invalid_argument("remap: map tables do not hold width * height entries");
    }
    if (y < 0 || y >= map.height) {
        throw std::out_of_range("remap_row: row " + std::to_string(y) + " outside 0.." +
                                std::to_string(map.height - 1));
    }
    const int f = map.frac_bits;
    const std::uint32_t one = std::uint32_t{1} << f;
    const std::int32_t frac_mask = static_cast<std::int32_t>(one) - 1;
    const std::uint32_t half = f > 0 ? std::uint32_t{1} << (2 * f - 1) : 0;
    const std::size_t base = static_cast<std::size_t>(y) * map.width;
    for (int x = 0; x < map.width; ++x) {
        const std::size_t i = base + x;
        if (!map.inside(i)) {
            out[x] = 0;
            continue;
        }
        const int x0 = map.src_x[i] >> f;
        const int y0 = map.src_y[i] >> f;
        const std::uint32_t fx = static_cast<std::uint32_t>(map.src_x[i] & frac_mask);
        const std::uint32_t fy = static_cast<std::uint32_t>(map.src_y[i] & frac_mask);
        // A neighbour of weight 0 is not read; inside() guarantees the others exist.
        const int x1 = fx != 0 ? x0 + 1 : x0;
        const std::uint8_t* r0 = src.row(y0);
        const std::uint8_t* r1 = fy != 0 ? src.row(y0 + 1) : r0;
        const std::uint32_t top = r0[x0] * (one - fx) + r0[x1] * fx;
        const std::uint32_t bottom = r1[x0] * (one - fx) + r1[x1] * fx;
        const std::uint32_t sum = top * (one - fy) + bottom * fy;  // 8 + 2f bits
        out[x] = static_cast<std::uint8_t>((sum + half) >> (2 * f));
    }
}

ImageU8 remap(const ImageU8& src, const RectifyMap& map) {
    ImageU8 dst(map.width, map.height);
    for (int y = 0; y < map.height; ++y) remap_row(src, map, y, dst.row(y));
    return dst;
}

}  // namespace binofeat
