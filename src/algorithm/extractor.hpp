// The streaming feature extractor: the golden model of the hardware in the paper's Figure 3,
// structured as the hardware is. Rows enter one at a time; an integral line buffer (the 52x52
// window), a 3-row det(H) buffer per scale (the 3x3 NMS window), the key-point flag FIFO and a
// 49-row smoothed-image buffer (the 49x49 BRIEF window) produce each key point as soon as the row
// that completes its windows has arrived. The whole-image function is a loop over push_row, so
// the reference tool and the SystemC extractor run exactly the same code.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "algorithm/feature.hpp"
#include "algorithm/image.hpp"

namespace binofeat {

class Extractor {
  public:
    // Reference: one pixel at a time, as kernels.hpp writes it (the readable definition).
    // Vector: rows at a time with the vector units; the same bits, several times faster.
    enum class Kernels { Reference, Vector };

    Extractor(int width, int height, const ExtractorParams& params,
              const BriefPattern& pattern = default_brief_pattern(),
              Kernels kernels = Kernels::Vector);
    ~Extractor();
    Extractor(const Extractor&) = delete;
    Extractor& operator=(const Extractor&) = delete;

    // Feeds the next image row (width pixels). Appends to `out`, in raster order, the key points
    // whose windows this row completes. After the last row of an image the extractor is ready for
    // the next image of the same size.
    void push_row(const std::uint8_t* row, std::vector<Feature>& out);

    // Rows that follow a key point's row before it is emitted: a key point on row y leaves when
    // row y + emit_delay_rows() has been pushed (the same holds for columns).
    static constexpr int emit_delay_rows() { return kDescribeReach; }

    int width() const { return width_; }
    int height() const { return height_; }

    struct Impl;

  private:
    int width_, height_;
    std::unique_ptr<Impl> impl_;
};

// Every key point of one image, in raster order (no record cap).
std::vector<Feature> extract(const ImageU8& img, const ExtractorParams& params,
                             const BriefPattern& pattern = default_brief_pattern(),
                             Extractor::Kernels kernels = Extractor::Kernels::Vector);

// BRIEF descriptor of (x, y) computed directly from the image: the 9x9 box sums around each
// sample. Independent of the Extractor's line buffers; tests use it to recompute descriptors.
Descriptor describe_direct(const ImageU8& img, int x, int y, const BriefPattern& pattern);

// The record cap of a multi-buffer section: the first `capacity` records in stream order are
// kept, the rest are dropped. Returns the number dropped.
std::size_t apply_record_cap(std::vector<Feature>& features, int capacity);

}  // namespace binofeat
