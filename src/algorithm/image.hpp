// Plain image planes shared by the reference algorithm and the SystemC models.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace binofeat {

// A row-major plane of pixels. Width and height are in pixels; no padding between rows.
template <typename T>
struct Plane {
    int width = 0;
    int height = 0;
    std::vector<T> data;

    Plane() = default;
    Plane(int w, int h, T fill = T{})
        : width(w), height(h), data(static_cast<std::size_t>(w) * h, fill) {}

    T* row(int y) { return data.data() + static_cast<std::size_t>(y) * width; }
    const T* row(int y) const { return data.data() + static_cast<std::size_t>(y) * width; }
    T& at(int x, int y) { return row(y)[x]; }
    const T& at(int x, int y) const { return row(y)[x]; }
    bool empty() const { return data.empty(); }
};

using ImageU8 = Plane<std::uint8_t>;

// Asks the cache for `bytes` bytes at `p` ahead of their use (a hint: no effect on results).
inline void prefetch(const void* p, std::size_t bytes) {
    const auto* b = static_cast<const char*>(p);
    for (std::size_t i = 0; i < bytes; i += 64) __builtin_prefetch(b + i);
}

}  // namespace binofeat
