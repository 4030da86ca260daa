// Types and parameters of the reference algorithm: SURF-8 detection + BRIEF-128 description.
// The exact definitions (box filters, NMS, BRIEF, borders) are in docs/algorithm.md.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace binofeat {

constexpr int kScales = 8;                      // L = 9, 15, ..., 51
constexpr int kMaxFilterSide = 51;              // largest box filter; the integral window is 52x52
constexpr int kBriefPairs = 128;                // M
constexpr int kBriefWindow = 49;                // N
constexpr int kBriefRadius = kBriefWindow / 2;  // offsets lie in [-24, 24]
constexpr int kSmoothSide = 9;                  // the averaging filter
constexpr int kSmoothRadius = kSmoothSide / 2;
// Reach of the detector around a key point: NMS needs det(H) at +-1, and det(H) at scale 7 needs
// the integral image +-25 rows/columns around its pixel.
constexpr int kDetectReach = (kMaxFilterSide - 1) / 2 + 1;  // 26
// Reach of the descriptor: BRIEF offsets +-24 and each sample's 9x9 box +-4.
constexpr int kDescribeReach = kBriefRadius + kSmoothRadius;  // 28
// Only pixels whose every window fits inside the image can be key points.
constexpr int kBorder = kDescribeReach > kDetectReach ? kDescribeReach : kDetectReach;
// Bits of a key-point record's x and y, and of the result word's coordinates
// (soc.coordinate_bits, docs/formats.md): the paper's 10 (images up to 1024 px each way), and
// the range a design may choose. 13 is the most the 64-bit result word holds with its kind and
// 8-bit distance (1 + 4 x 13 + 8 = 61).
constexpr int kPaperCoordinateBits = 10;
constexpr int kMinCoordinateBits = 8;
constexpr int kMaxCoordinateBits = 13;
// The fewest coordinate bits that number `side` pixels 0..side-1 (at least 1).
constexpr int coordinate_bits_for(int side) {
    int bits = 1;
    while ((1 << bits) < side) ++bits;
    return bits;
}

inline constexpr int filter_side(int scale) {
    return 9 + 6 * scale;
}

enum class Datapath { Fixed, Float };

// Widths of the fixed-point datapath (docs/fixed_point.md). All values are configurable.
struct FixedPointFormat {
    int integral_bits = 28;      // integral image word, wraps modulo 2^bits
    int inv_area_shift = 24;     // 1/L^2 as round(2^shift / L^2)
    int response_frac_bits = 8;  // fraction bits of Dxx/L^2, Dyy/L^2, Dxy/L^2
    int omega_frac_bits = 10;    // omega as round(omega * 2^bits)
};

struct ExtractorParams {
    Datapath datapath = Datapath::Fixed;
    double threshold = 150.0;  // det(H) of the area-normalised responses, intensities 0..255
    double omega = 0.9;        // Eq. 3 weight (Bay et al.)
    FixedPointFormat fx;
};

struct MatchParams {
    int hamming_threshold = 24;  // distance <= threshold passes
    int parallel_tolerance = 2;  // stereo: |yL - yR| <= tolerance
    int max_disparity = 128;     // stereo: 0 <= xL - xR <= max_disparity
    int ratio_percent = 0;       // ratio test: best * 100 < ratio * second best (0: off)
    bool left_right = false;     // stereo: the right point's best left point must be the query
};

struct AlgoParams {
    ExtractorParams extractor;
    MatchParams match;
    int max_records = 1024;  // records a multi-buffer section holds per image
};

// 128-bit BRIEF descriptor. Pair 0 is the most significant bit of `hi`.
struct Descriptor {
    std::uint64_t hi = 0;
    std::uint64_t lo = 0;
    bool operator==(const Descriptor& o) const { return hi == o.hi && lo == o.lo; }
    bool bit(int pair) const {
        return pair < 64 ? (hi >> (63 - pair)) & 1u : (lo >> (127 - pair)) & 1u;
    }
    void set_bit(int pair) {
        if (pair < 64) {
            hi |= std::uint64_t{1} << (63 - pair);
        } else {
            lo |= std::uint64_t{1} << (127 - pair);
        }
    }
    std::string hex() const;
};

inline int hamming(const Descriptor& a, const Descriptor& b) {
    return __builtin_popcountll(a.hi ^ b.hi) + __builtin_popcountll(a.lo ^ b.lo);
}

// One key point as the feature extractor emits it: the record (descriptor + x + y, 148 bits with
// the paper's 10-bit coordinates; soc.coordinate_bits sets their width in the hardware, here they
// are ints) plus the strongest scale and its response, which the reference also reports.
struct Feature {
    int x = 0;
    int y = 0;
    int scale = 0;        // 0..7, the scale at which det(H) is the largest local maximum
    double response = 0;  // det(H) in the normalised units of the threshold
    Descriptor descriptor;
    bool operator==(const Feature& o) const {
        return x == o.x && y == o.y && scale == o.scale && response == o.response &&
               descriptor == o.descriptor;
    }
};

// BRIEF sampling pattern: offsets (x1, y1, x2, y2) from the key point for each pair.
struct BriefPair {
    int x1, y1, x2, y2;
};
using BriefPattern = std::array<BriefPair, kBriefPairs>;

// The default pattern: Calonder et al.'s isotropic Gaussian (sigma = N/5) from a fixed seed,
// clipped to the window. The generator is spelled out in brief.cpp and docs/algorithm.md.
constexpr std::uint32_t kBriefSeed = 20161209;
const BriefPattern& default_brief_pattern();
BriefPattern generate_brief_pattern(std::uint32_t seed);

}  // namespace binofeat
