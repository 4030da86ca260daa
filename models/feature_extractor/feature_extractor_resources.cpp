#include "feature_extractor/feature_extractor_resources.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "algorithm/kernels.hpp"
#include "common/resource_primitives.hpp"

namespace binofeat::model {

using namespace fabric;

namespace {

// Widths of the fixed-point Hessian core at one scale, sized as src/algorithm/kernels.hpp
// computes: box sums are integral words, products carry the full width of their operands
// (docs/resources.md).
struct HessianWidths {
    int integral = 0;  // box-sum word
    int inv = 0;       // 1/L^2 constant as a signed operand
    int rxx = 0;       // Dxx = all - 3 mid (Dyy alike)
    int rxy = 0;       // Dxy = a + b - c - d
    int xx = 0;        // normalised Dxx, Dyy
    int xy = 0;        // normalised Dxy
    int omega = 0;     // omega as a signed operand
    int wxy = 0;       // omega * xy
    int det = 0;       // xx*yy - wxy^2
};

int integral_word_bits(int width, int height, const ExtractorParams& algorithm) {
    const std::uint64_t full = static_cast<std::uint64_t>(width) * height * 255u;
    return std::min(algorithm.fx.integral_bits, unsigned_bits(full));
}

HessianWidths hessian_widths(int width, int height, const ExtractorParams& algorithm, int scale) {
    const FixedPointFormat& fx = algorithm.fx;
    const FixedConstants k = fixed_constants(algorithm);
    HessianWidths h;
    h.integral = integral_word_bits(width, height, algorithm);
    h.inv = unsigned_bits(static_cast<std::uint64_t>(k.inv_area[scale])) + 1;
    h.rxx = h.integral + 3;  // (-3 * 2^b, 2^b)
    h.rxy = h.integral + 2;  // (-2 * 2^b, 2 * 2^b)
    const int shift = fx.inv_area_shift - fx.response_frac_bits;
    h.xx = h.rxx + h.inv - shift;
    h.xy = h.rxy + h.inv - shift;
    h.omega = unsigned_bits(static_cast<std::uint64_t>(std::max<std::int64_t>(k.omega_q, 0))) + 1;
    h.wxy = h.xy + h.omega - fx.omega_frac_bits;
    h.det = 2 * std::max(h.xx, h.wxy) + 1;
    return h;
}

// Tap delays of one Hessian core on the integral window: per row offset, the delays from the
// core's newest column (c + 1) back to each box corner.
std::map<int, std::set<int>> hessian_taps(int scale) {
    const HessianGeometry g = hessian_geometry(scale);
    const int newest = (g.side - 1) / 2 + 1;
    std::map<int, std::set<int>> taps;
    const Box boxes[] = {g.dxx_all, g.dxx_mid, g.dyy_all, g.dyy_mid,
                         g.dxy[0],  g.dxy[1],  g.dxy[2],  g.dxy[3]};
    for (const Box& b : boxes) {
        for (int y : {b.y0, b.y1}) {
            for (int x : {b.x0, b.x1}) taps[y].insert(newest - x);
        }
    }
    return taps;
}

// The rows a window taps, as a set of row offsets.
std::set<int> tapped_rows(const std::map<int, std::set<int>>& taps) {
    std::set<int> rows;
    for (const auto& row_taps : taps) rows.insert(row_taps.first);
    return rows;
}

// A window's line memory: the rows between the newest (live) row and the oldest tapped one,
// cut into delay segments between consecutive tapped rows; a segment of n rows is one FIFO of
// n x width words (untapped rows merge into their neighbour's segment).
Resources line_memory(const std::set<int>& rows, int newest, int width, int bits) {
    Resources r;
    int previous = newest;
    for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
        if (*it >= newest) continue;
        r += bram_fifo(static_cast<std::uint64_t>(previous - *it) * width, bits);
        previous = *it;
    }
    return r;
}

// The integral window as the whole extractor sees it: the Hessian rows plus the two integral
// rows the averaging filter reads (its corners are 9 rows apart, at the newest row).
std::set<int> integral_window_rows() {
    std::set<int> rows;
    for (int s = 0; s < kScales; ++s) {
        const auto t = tapped_rows(hessian_taps(s));
        rows.insert(t.begin(), t.end());
    }
    const int newest = *rows.rbegin();
    rows.insert(newest);
    rows.insert(newest - kSmoothSide);
    return rows;
}

int pipeline_valid_bits(const FeatureExtractorConfig& cfg) {
    return std::max(1, cfg.pipeline_cycles);
}

}  // namespace

BlockCost detector_resources(const FeatureExtractorConfig& cfg, int width, int height,
                             const ExtractorParams& algorithm) {
    const int largest_newest = (kMaxFilterSide - 1) / 2 + 1;
    Resources r;
    int det_store = 0;
    for (int s = 0; s < kScales; ++s) {
        const HessianWidths h = hessian_widths(width, height, algorithm, s);
        const int store = std::min(h.det, kDspP);
        det_store = std::max(det_store, store);
        Resources core = column_chains(hessian_taps(s), h.integral);
        core += adder(h.integral) * 24;  // 8 four-corner box sums, 3 add/sub each
        core += adder(h.rxy) * 3;        // Dxy = a + b - c - d
        const int t3 = dsp_tiles(h.integral + 1, 3);
        const int tw = dsp_tiles(h.xy, h.omega);
        core.dsp += 2 * t3;  // all - 3 mid (Dxx, Dyy)
        core.dsp += 2 * dsp_tiles(h.rxx, h.inv) + dsp_tiles(h.rxy, h.inv);  // normalisation
        core.dsp += tw;                                                     // omega * xy
        core.dsp += dsp_tiles(h.xx, h.xx) + dsp_tiles(h.wxy, h.wxy);        // det in one P cascade
        core += delay_line(dsp_latency(t3) - 2, h.rxy);  // Dxy waits for the x3 DSPs
        core += delay_line(dsp_latency(tw), h.xx) * 2;   // xx, yy wait for omega
        const int newest = (hessian_geometry(s).side - 1) / 2 + 1;
        core += delay_line(largest_newest - newest, store);  // align det to scale 7
        r += core;
    }
    // Non-maximum suppression: per scale two det line FIFOs and a 3x3 register window; per
    // candidate scale (1..6) 26 neighbour compares and the threshold, results registered.
    const int candidates = kScales - 2;
    r += bram_fifo(static_cast<std::uint64_t>(width), det_store) * (2 * kScales);
    r += flip_flops(kScales * 9.0 * det_store);
    r += compares(candidates * 27, det_store) + flip_flops(candidates * 27.0) +
         logic_luts(candidates * 5.0);
    // Key-point flag FIFO: the flag is ready (kDescribeReach - kDetectReach) rows before the
    // descriptor's window is complete, plus the pipeline.
    const std::uint64_t flag_depth =
        static_cast<std::uint64_t>(kDescribeReach - kDetectReach) * width +
        static_cast<std::uint64_t>(pipeline_valid_bits(cfg));
    r += bram_fifo(flag_depth, 1);
    r += delay_line(pipeline_valid_bits(cfg), 1) + stream_handshake();
    r += counter(unsigned_bits(static_cast<std::uint64_t>(width - 1))) +
         counter(unsigned_bits(static_cast<std::uint64_t>(height - 1)));
    r *= cfg.count;
    const HessianWidths h0 = hessian_widths(width, height, algorithm, 0);
    return {"feature_extractor.detector", r,
            std::to_string(cfg.count) + " x (8 Hessian cores with their column taps at " +
                std::to_string(h0.integral) + " b, 3x3x3 NMS on " + std::to_string(det_store) +
                "-bit det(H) with 16 line FIFOs, flag FIFO " + std::to_string(flag_depth) +
                " x 1)"};
}

BlockCost descriptor_resources(const FeatureExtractorConfig& cfg, int width, int height,
                               int coordinate_bits, const ExtractorParams& algorithm) {
    const int integral_bits = integral_word_bits(width, height, algorithm);
    const int sample_bits =
        unsigned_bits(static_cast<std::uint64_t>(kSmoothSide) * kSmoothSide * 255u);
    Resources r;
    // Integrator (row running sum, vertical add) and the shared 52-row integral line memory.
    r += adder(unsigned_bits(static_cast<std::uint64_t>(width) * 255u)) + adder(integral_bits) +
         flip_flops(8);
    const std::set<int> integral_rows = integral_window_rows();
    r += line_memory(integral_rows, *integral_rows.rbegin(), width, integral_bits);
    // Averaging filter: four corners (modulo 2^sample_bits, the box sum fits), one adder, two
    // subtractors.
    r += (delay_line(kSmoothSide, sample_bits) + flip_flops(sample_bits)) * 2 +
         adder(sample_bits) * 3;
    // The 49-row window of smoothed samples: line memory, column taps at the pattern's points,
    // one input register per distinct sample, 128 compares, the registered descriptor bits.
    std::map<int, std::set<int>> taps;
    std::set<std::pair<int, int>> points;
    for (const BriefPair& p : default_brief_pattern()) {
        taps[p.y1].insert(kBriefRadius - p.x1);
        taps[p.y2].insert(kBriefRadius - p.x2);
        points.insert({p.x1, p.y1});
        points.insert({p.x2, p.y2});
    }
    r += line_memory(tapped_rows(taps), kBriefRadius, width, sample_bits);
    r += column_chains(taps, sample_bits);
    r += flip_flops(static_cast<double>(points.size()) * sample_bits);
    r += compares(kBriefPairs, sample_bits) + flip_flops(kBriefPairs);
    // Coordinate generator with the border test, the record register, the stream output.
    const int x_bits = unsigned_bits(static_cast<std::uint64_t>(width - 1));
    const int y_bits = unsigned_bits(static_cast<std::uint64_t>(height - 1));
    r += counter(x_bits) + counter(y_bits) + compares(2, x_bits) + compares(2, y_bits);
    r += flip_flops(record_bits(coordinate_bits)) + stream_handshake();
    r *= cfg.count;
    return {"feature_extractor.descriptor", r,
            std::to_string(cfg.count) + " x (integrator + 52-row integral line memory at " +
                std::to_string(integral_bits) + " b, averaging filter, 49-row window of " +
                std::to_string(sample_bits) + "-bit samples, " + std::to_string(points.size()) +
                " taps, 128 compares)"};
}

}  // namespace binofeat::model
