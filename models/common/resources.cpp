#include "common/resources.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "algorithm/kernels.hpp"

namespace binofeat::model {

namespace {

// Per-primitive costs (docs/resources.md, "Calibration constants"). The two marked
// "calibrated" were chosen against Table 1 among the values the fabric allows; the others
// follow from the 7-series primitives.
constexpr double kLutPerAddBit = 1.0;  // carry-chain adder/subtractor: one LUT per bit
constexpr double kLutPerCmpBit = 0.5;  // calibrated (0.5..1): LUT6_2 + CARRY4, two bit pairs
constexpr int kSrlMinRun = 2;          // calibrated (2..3): untapped stages packed into an SRL
constexpr int kSrlDepth = 32;          // SRLC32E
constexpr int kFifoCtrlFlagBits = 2;   // a FIFO's empty/full flags (a LUT and a FF each)
constexpr int kDspA = 25;              // DSP48E1 A port (signed)
constexpr int kDspB = 18;              // B port (signed)
constexpr int kDspChunk = 17;          // cascade shift: lower chunks are 17-bit unsigned
constexpr int kDspP = 48;              // accumulator width
constexpr int kDspLatency = 3;         // AREG/BREG, MREG, PREG; +1 per cascaded tile
constexpr int kAxiAddrBits = 32;       // AXI address
constexpr int kAxiChannelLut = 12;     // AW/W/B (or AR/R) handshake FSM
constexpr int kAxiChannelFf = 8;
constexpr int kHandshakeLut = 10;  // an AXI-Stream valid/ready stage with stall
constexpr int kHandshakeFf = 4;
constexpr int kRecordCoordBits = 10;  // the record's x and y fields (docs/formats.md)
constexpr int kRecordBits = kBriefPairs + 2 * kRecordCoordBits;  // 148
constexpr int kDistanceBits = 8;                                 // Hamming distance 0..128
constexpr int kResultFieldBits = 1 + 4 * kRecordCoordBits + kDistanceBits;  // kind, 2 points, d
constexpr int kTxWordBits = 64;
constexpr int kMbSections = 5;  // multi-buffer ring (models/multi_buffer.hpp)

// Bits of an unsigned value 0..v (at least 1).
int ubits(std::uint64_t v) {
    int b = 1;
    while (b < 64 && (std::uint64_t{1} << b) <= v) ++b;
    return b;
}
// Address bits of a memory of `depth` words.
int abits(std::uint64_t depth) {
    return ubits(depth > 0 ? depth - 1 : 0);
}

Resources lut(double n) {
    Resources r;
    r.lut = n;
    return r;
}
Resources ff(double n) {
    Resources r;
    r.ff = n;
    return r;
}
// A w-bit adder/subtractor, registered or not.
Resources adder(int w, bool registered = true) {
    Resources r;
    r.lut = kLutPerAddBit * w;
    r.ff = registered ? w : 0;
    return r;
}
// n magnitude compares of w bits (combinational; results registered separately).
Resources compares(int n, int w) {
    return lut(kLutPerCmpBit * n * w);
}
// An n:1 multiplexer of w bits: a LUT6 is a 4:1 mux, F7/F8 widen it to 16:1 for free; a 2:1
// mux of two bits shares one LUT6_2.
double mux_luts(int n) {
    if (n <= 1) return 0;
    if (n == 2) return 0.5;
    const int first = (n + 3) / 4;
    return first + (n > 16 ? mux_luts((n + 15) / 16) : 0);
}
Resources mux(int n, int w) {
    return lut(mux_luts(n) * w);
}
// A counter of w bits: an incrementer and its register.
Resources counter(int w) {
    return adder(w, true);
}
// A d-stage delay of w bits: the last stage is a flip-flop, the stages before it an SRL when
// there are at least kSrlMinRun of them (Vivado's SRL + FF), else flip-flops.
Resources delay_line(int d, int w) {
    Resources r;
    if (d <= 0 || w <= 0) return r;
    const int inner = d - 1;
    if (inner >= kSrlMinRun) {
        r.lutram = static_cast<double>(w) * ((inner + kSrlDepth - 1) / kSrlDepth);
        r.ff = w;
    } else {
        r.ff = static_cast<double>(w) * d;
    }
    return r;
}
// Column registers of a window: per row, a chain from the line-memory output through the tap
// delays (delay 0 is the memory's own output register).
Resources column_chains(const std::map<int, std::set<int>>& row_delays, int w) {
    Resources r;
    for (const auto& [row, delays] : row_delays) {
        int prev = 0;
        for (int d : delays) {
            if (d <= 0) continue;
            r += delay_line(d - prev, w);
            prev = d;
        }
    }
    return r;
}
// A BRAM FIFO's control ("the Shift Register is built with block RAMs and FIFOs"): write and
// read pointers (incrementers) and the empty/full flags.
Resources fifo_control(std::uint64_t depth) {
    const int aw = abits(depth);
    Resources r = counter(aw) + counter(aw);
    r += lut(kFifoCtrlFlagBits) + ff(kFifoCtrlFlagBits);
    return r;
}
// A BRAM FIFO: the memory and its control.
Resources bram_fifo(std::uint64_t depth, int width) {
    Resources r = fifo_control(depth);
    r.bram += bram36_for(depth, width);
    return r;
}
// A dual-clock FIFO's control: pointers, their Gray copies and the synchronisers.
Resources async_fifo_control(std::uint64_t depth, int sync_stages) {
    const int aw = abits(depth);
    Resources r = counter(aw) + counter(aw);
    r += lut(2 * aw + kFifoCtrlFlagBits);                        // binary to Gray, flags
    r += ff(2 * aw + 2 * sync_stages * aw + kFifoCtrlFlagBits);  // Gray regs, syncs
    return r;
}
// DSP48E1 slices of a signed a x b multiply: the operand on B is cut into a signed top chunk of
// up to 18 bits and 17-bit unsigned lower chunks, likewise on A (25-bit top); the partial
// products are summed in the P cascade. The cheaper orientation is taken.
int dsp_tiles(int a, int b) {
    auto na = [](int w) { return 1 + (std::max(0, w - kDspA) + kDspChunk - 1) / kDspChunk; };
    auto nb = [](int w) { return 1 + (std::max(0, w - kDspB) + kDspChunk - 1) / kDspChunk; };
    return std::min(na(a) * nb(b), na(b) * nb(a));
}
int dsp_latency(int tiles) {
    return kDspLatency + tiles - 1;
}
// An AXI4 master (one direction): address register and incrementer, burst beat counter,
// outstanding-burst counter, channel handshakes, the data register of one beat.
Resources axi_master(const DdrConfig& ddr) {
    Resources r = counter(kAxiAddrBits);
    r += counter(ubits(static_cast<std::uint64_t>(ddr.burst_beats)));
    r += counter(ubits(static_cast<std::uint64_t>(ddr.outstanding)));
    r += lut(kAxiChannelLut) + ff(kAxiChannelFf);
    r += ff(8.0 * ddr.beat_bytes);
    return r;
}
Resources handshake() {
    return lut(kHandshakeLut) + ff(kHandshakeFf);
}

// Widths of the fixed-point Hessian core at one scale, sized as src/algorithm/kernels.hpp computes:
// box sums are integral words, products carry the full width of their operands (docs/resources.md).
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

int integral_word_bits(const SocConfig& cfg) {
    const std::uint64_t full = static_cast<std::uint64_t>(cfg.width) * cfg.height * 255u;
    return std::min(cfg.algo.extractor.fx.integral_bits, ubits(full));
}

HessianWidths hessian_widths(const SocConfig& cfg, int scale) {
    const FixedPointFormat& fx = cfg.algo.extractor.fx;
    const FixedConstants k = fixed_constants(cfg.algo.extractor);
    HessianWidths h;
    h.integral = integral_word_bits(cfg);
    h.inv = ubits(static_cast<std::uint64_t>(k.inv_area[scale])) + 1;
    h.rxx = h.integral + 3;  // (-3 * 2^b, 2^b)
    h.rxy = h.integral + 2;  // (-2 * 2^b, 2 * 2^b)
    const int shift = fx.inv_area_shift - fx.response_frac_bits;
    h.xx = h.rxx + h.inv - shift;
    h.xy = h.rxy + h.inv - shift;
    h.omega = ubits(static_cast<std::uint64_t>(std::max<std::int64_t>(k.omega_q, 0))) + 1;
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
template <typename Map>
std::set<int> tapped_rows(const Map& taps) {
    std::set<int> rows;
    for (const auto& kv : taps) rows.insert(kv.first);
    return rows;
}

// A window's line memory: the rows between the newest (live) row and the oldest tapped one,
// cut into delay segments between consecutive tapped rows; a segment of n rows is one FIFO of
// n x width words (untapped rows merge into their neighbour's segment).
Resources line_memory(const std::set<int>& rows, int newest, int width, int bits) {
    Resources r;
    int prev = newest;
    for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
        if (*it >= newest) continue;
        r += bram_fifo(static_cast<std::uint64_t>(prev - *it) * width, bits);
        prev = *it;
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

int pipeline_valid_bits(const SocConfig& cfg) {
    return std::max(1, cfg.feature_extractor.pipeline_cycles);
}

BlockCost capture(const SocConfig& cfg, const std::string& side) {
    const std::uint64_t depth = static_cast<std::uint64_t>(cfg.capture.fifo_lines) * cfg.width;
    Resources r = async_fifo_control(depth, cfg.capture.cdc_cycles);
    r.bram += bram36_for(depth, 8);
    r += ff(2 * (8 + 2));  // DVP data, HREF, VSYNC, double-registered at the pins
    r += counter(ubits(static_cast<std::uint64_t>(cfg.width - 1)));
    r += counter(ubits(static_cast<std::uint64_t>(cfg.height - 1)));
    r += ff(8.0 * cfg.ddr.beat_bytes) +
         counter(ubits(static_cast<std::uint64_t>(cfg.ddr.beat_bytes)));
    r += axi_master(cfg.ddr);
    r += handshake();
    return {"capture_" + side, r,
            "DVP registers, " + std::to_string(cfg.capture.fifo_lines) + "-line dual-clock FIFO (" +
                std::to_string(depth) + " x 8 b), pixel packer, AXI4 write master"};
}

BlockCost rectifier(const SocConfig& cfg) {
    const int lanes = cfg.feature_extractor.count;
    const bool calibrated = !cfg.rectifier.calib.empty();
    const int fb = [&] {  // models/rectifier.cpp lut_field_bits, re-derived
        const std::uint64_t largest =
            static_cast<std::uint64_t>(std::max(cfg.width, cfg.height) - 1)
            << cfg.rectifier.frac_bits;
        return ubits(largest) + 1;  // and a sign bit for the outside marker
    }();
    const int entry_bits = 2 * fb;
    const int entry_bytes = (entry_bits + 7) / 8;
    Resources lane;
    // Line buffer in four banks (row parity x column parity): a 2x2 neighbourhood reads one
    // pixel from each bank per clock.
    const std::uint64_t bank =
        static_cast<std::uint64_t>((cfg.rectifier.line_buffer_lines + 1) / 2) *
        ((cfg.width + 1) / 2);
    const int baw = abits(bank);
    lane.bram += 4 * bram36_for(bank, 8);
    lane += adder(baw) * 4 + counter(baw);   // four read addresses, the write one
    lane += ff(2.0 * fb) + compares(2, fb);  // LUT entry, outside test
    lane += compares(1, ubits(static_cast<std::uint64_t>(cfg.height))) + counter(ubits(cfg.height));
    const int f = cfg.rectifier.frac_bits;
    lane.dsp += 4 * dsp_tiles(9, f + 2) + 2 * dsp_tiles(8 + f + 1, f + 2);  // bilinear, 6 products
    lane += ff(4 * 8 + 2 * f + 8);  // neighbours, fractions, output pixel
    lane += handshake();
    lane += ff(8.0 * cfg.ddr.beat_bytes) + mux(cfg.ddr.beat_bytes / 2, 16);  // beat to pixel pairs
    std::string lut_basis = "identity map: no table";
    if (calibrated && cfg.rectifier.map == "lut_ddr") {
        const std::uint64_t depth =
            static_cast<std::uint64_t>(cfg.rectifier.lut_fifo_rows) * cfg.width;
        lane += bram_fifo(depth, entry_bits);
        lane += ff(2.0 * 8 * cfg.ddr.beat_bytes) + mux(2 * cfg.ddr.beat_bytes * 8 / entry_bits + 1,
                                                       entry_bits);  // beat-to-entry gearbox
        lut_basis = "LUT FIFO " + std::to_string(cfg.rectifier.lut_fifo_rows) + " rows x " +
                    std::to_string(entry_bytes) + " B per lane";
    }
    Resources r = lane * lanes;
    r += axi_master(cfg.ddr);  // frame read engine
    if (calibrated && cfg.rectifier.map == "lut_ddr") r += axi_master(cfg.ddr);  // LUT engine
    if (calibrated && cfg.rectifier.map == "lut_bram") {
        const std::uint64_t entries = static_cast<std::uint64_t>(cfg.width) * cfg.height;
        r.bram += cfg.cameras() * bram36_for(entries, entry_bits);
        r += counter(abits(entries)) * lanes;
        lut_basis = "both tables on chip: " + std::to_string(cfg.cameras()) + " x " +
                    std::to_string(entries) + " x " + std::to_string(entry_bits) + " b";
    }
    return {"rectifier", r,
            std::to_string(lanes) + " lane(s): " + std::to_string(cfg.rectifier.line_buffer_lines) +
                "-line buffer in 4 banks, bilinear (6 products), " + lut_basis};
}

BlockCost detector(const SocConfig& cfg) {
    const int largest_newest = (kMaxFilterSide - 1) / 2 + 1;
    Resources r;
    int det_store = 0;
    for (int s = 0; s < kScales; ++s) {
        const HessianWidths h = hessian_widths(cfg, s);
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
    r += bram_fifo(static_cast<std::uint64_t>(cfg.width), det_store) * (2 * kScales);
    r += ff(kScales * 9.0 * det_store);
    r += compares(candidates * 27, det_store) + ff(candidates * 27.0) + lut(candidates * 5.0);
    // Key-point flag FIFO: the flag is ready (kDescribeReach - kDetectReach) rows before the
    // descriptor's window is complete, plus the pipeline.
    const std::uint64_t flag_depth =
        static_cast<std::uint64_t>(kDescribeReach - kDetectReach) * cfg.width +
        static_cast<std::uint64_t>(pipeline_valid_bits(cfg));
    r += bram_fifo(flag_depth, 1);
    r += delay_line(pipeline_valid_bits(cfg), 1) + handshake();
    r += counter(ubits(static_cast<std::uint64_t>(cfg.width - 1))) +
         counter(ubits(static_cast<std::uint64_t>(cfg.height - 1)));
    r *= cfg.feature_extractor.count;
    const HessianWidths h0 = hessian_widths(cfg, 0);
    return {"feature_extractor.detector", r,
            std::to_string(cfg.feature_extractor.count) +
                " x (8 Hessian cores with their column taps at " + std::to_string(h0.integral) +
                " b, 3x3x3 NMS on " + std::to_string(det_store) +
                "-bit det(H) with 16 line FIFOs, flag FIFO " + std::to_string(flag_depth) +
                " x 1)"};
}

BlockCost descriptor(const SocConfig& cfg) {
    const int ib = integral_word_bits(cfg);
    const int sb = ubits(static_cast<std::uint64_t>(kSmoothSide) * kSmoothSide * 255u);
    Resources r;
    // Integrator (row running sum, vertical add) and the shared 52-row integral line memory.
    r += adder(ubits(static_cast<std::uint64_t>(cfg.width) * 255u)) + adder(ib) + ff(8);
    const std::set<int> irows = integral_window_rows();
    r += line_memory(irows, *irows.rbegin(), cfg.width, ib);
    // Averaging filter: four corners (modulo 2^sb, the box sum fits), one adder, two subtractors.
    r += (delay_line(kSmoothSide, sb) + ff(sb)) * 2 + adder(sb) * 3;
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
    r += line_memory(tapped_rows(taps), kBriefRadius, cfg.width, sb);
    r += column_chains(taps, sb);
    r += ff(static_cast<double>(points.size()) * sb);
    r += compares(kBriefPairs, sb) + ff(kBriefPairs);
    // Coordinate generator with the border test, the record register, the stream output.
    const int cx = ubits(static_cast<std::uint64_t>(cfg.width - 1));
    const int cy = ubits(static_cast<std::uint64_t>(cfg.height - 1));
    r += counter(cx) + counter(cy) + compares(2, cx) + compares(2, cy);
    r += ff(kRecordBits) + handshake();
    r *= cfg.feature_extractor.count;
    return {"feature_extractor.descriptor", r,
            std::to_string(cfg.feature_extractor.count) +
                " x (integrator + 52-row integral line memory at " + std::to_string(ib) +
                " b, averaging filter, 49-row window of " + std::to_string(sb) + "-bit samples, " +
                std::to_string(points.size()) + " taps, 128 compares)"};
}

int record_count_bits(const SocConfig& cfg) {
    return ubits(static_cast<std::uint64_t>(cfg.algo.max_records));
}

BlockCost multi_buffer(const SocConfig& cfg) {
    const std::uint64_t records = static_cast<std::uint64_t>(cfg.algo.max_records);
    const int aw = abits(records);
    const int cw = record_count_bits(cfg);
    const int readers = cfg.binocular() ? 3 : 2;  // RP, RL (, RR)
    const int writers = cfg.feature_extractor.count;
    Resources r;
    r.bram += kMbSections * bram36_for(records, kRecordBits);
    r += counter(aw) * writers;
    if (writers > 1) r += mux(writers, kRecordBits) * kMbSections;
    r += counter(aw) * readers;
    r += mux(readers, aw) * kMbSections;  // each section's read address
    r += mux(kMbSections, kRecordBits) * readers + ff(static_cast<double>(kRecordBits) * readers);
    // Record counts of the 5 sections: one quad-port distributed RAM (RAM32M: 32 x 2 bits, a
    // write port and three read ports) per 2 bits.
    r.lutram += 4.0 * ((cw + 1) / 2);
    r +=
        ff(3.0 * ubits(kMbSections - 1)) + lut(2.0 * kMbSections) + ff(2.0 * kMbSections);  // roles
    r += handshake() * (writers + 1);
    return {"multi_buffer", r,
            std::to_string(kMbSections) + " sections x " + std::to_string(records) + " x " +
                std::to_string(kRecordBits) + " b, " + std::to_string(readers) +
                " read ports (5:1 muxes), " + std::to_string(writers) + " write port(s)"};
}

BlockCost match_executor(const SocConfig& cfg) {
    const int n = std::max(1, cfg.match_executor.cores);
    const int kinds = cfg.binocular() ? 2 : 1;  // T (and S) cores per group
    const int cw = record_count_bits(cfg);
    Resources core;
    // XOR merged into the popcount's first level: a LUT6_2 counts 3 XORed bit pairs (2 bits),
    // then a tree of ripple adders; distance registered.
    int values = (kBriefPairs + 2) / 3;
    int w = 2;
    core += lut(values);
    while (values > 1) {
        const int pairs = values / 2;
        core += lut(kLutPerAddBit * pairs * w);
        values -= pairs;
        ++w;
    }
    core += ff(kDistanceBits);
    core += compares(1, kDistanceBits);                    // new < best
    core += ff(kDistanceBits + 2 * kRecordCoordBits + 1);  // best distance, its point, valid
    core += compares(1, kDistanceBits);                    // threshold check
    const bool ratio = cfg.algo.match.ratio_percent > 0;
    if (ratio) {
        // The ratio test: a second-best distance register and its compare, and the products
        // best x 100 and ratio x second (constant and 7-bit multipliers as shift-add adders).
        core += ff(kDistanceBits) + compares(1, kDistanceBits);
        core += adder(kDistanceBits + 7, false) * 3 + compares(1, kDistanceBits + 7);
    }
    Resources stereo_checks = adder(kRecordCoordBits + 1, false) * 2 +
                              compares(2, kRecordCoordBits + 1) + ff(2);  // |dy|, 0..max disp
    Resources group = ff(kRecordBits) + core * kinds;  // A register: current left i
    if (cfg.binocular()) group += stereo_checks;
    Resources r = group * n;
    r += ff(2.0 * kRecordCoordBits * kinds);  // candidate point, aligned to d
    // Transport: one result per cycle from the 2N cores into the Tx word.
    r += mux(n * kinds, kResultFieldBits) + ff(kTxWordBits) + counter(ubits(n * kinds));
    // FSM (LOAD, RUNNING, TRANSPORT, CLEAR, idle), query and candidate counters, RUNNING DONE,
    // the last iteration's core-enable mask, the checks' threshold registers.
    r += ff(5) + lut(10) + counter(cw) * (1 + kinds) + compares(kinds, cw);
    r += lut(n) + ff(n);
    r += ff(kDistanceBits + (kRecordCoordBits + 1) * 2) + lut(10);
    r += handshake();
    const bool lr = cfg.binocular() && cfg.algo.match.left_right;
    if (lr) {
        // The left-right check: a table of |RR| best-left indices (written by the reverse
        // pass, read at TRANSPORT), its index compare, and the pass's extra FSM state.
        r.bram += bram36_for(static_cast<std::uint64_t>(cfg.algo.max_records), cw);
        r += compares(1, cw) + ff(cw + 2) + lut(6);
    }
    return {"match_executor", r,
            std::to_string(n) + " groups x (148-bit A + " + std::to_string(kinds) +
                " cores: XOR/popcount 128, compare, distance/point registers, checks" +
                (ratio ? ", ratio test" : "") + "), FSM, " + std::to_string(n * kinds) +
                ":1 transport mux" + (lr ? ", left-right table" : "")};
}

BlockCost tx_fifo(const SocConfig& cfg) {
    const std::uint64_t depth = static_cast<std::uint64_t>(std::max(1, cfg.tx_fifo.depth));
    return {"tx_fifo", bram_fifo(depth, kTxWordBits) + handshake(),
            std::to_string(depth) + " x 64 b BRAM FIFO"};
}

BlockCost dma(const SocConfig& cfg) {
    const int rb = abits(static_cast<std::uint64_t>(std::max(1, cfg.dma.ring_bytes)));
    Resources r = axi_master(cfg.ddr);
    r += counter(rb) + compares(1, rb) + ff(kAxiAddrBits + rb);  // ring pointer, wrap; base, size
    r += counter(ubits(static_cast<std::uint64_t>(cfg.ddr.burst_beats))) + handshake();
    r += ff(kAxiAddrBits) + lut(10);  // status / frame-done registers
    return {"dma", r, "AXI4 write master, " + std::to_string(cfg.dma.ring_bytes) + "-byte ring"};
}

}  // namespace

Resources& Resources::operator+=(const Resources& o) {
    lut += o.lut;
    lutram += o.lutram;
    ff += o.ff;
    bram += o.bram;
    dsp += o.dsp;
    return *this;
}

Resources& Resources::operator*=(double k) {
    lut *= k;
    lutram *= k;
    ff *= k;
    bram *= k;
    dsp *= k;
    return *this;
}

Resources operator+(Resources a, const Resources& b) {
    return a += b;
}

Resources operator*(Resources a, double k) {
    return a *= k;
}

Device xc7z045() {
    Device d;
    d.part = "XC7Z045";
    d.capacity.lut = 218600;
    d.capacity.lutram = 70400;
    d.capacity.ff = 437200;
    d.capacity.bram = 545;
    d.capacity.dsp = 900;
    return d;
}

double bram36_for(std::uint64_t depth, int width) {
    if (depth == 0 || width <= 0) return 0;
    struct Aspect {
        std::uint64_t depth;
        int width;
        double cost;  // in RAMB36
    };
    static const Aspect aspects[] = {
        {32768, 1, 1}, {16384, 2, 1},  {8192, 4, 1},   {4096, 9, 1},  {2048, 18, 1},
        {1024, 36, 1}, {512, 72, 1},   {16384, 1, .5}, {8192, 2, .5}, {4096, 4, .5},
        {2048, 9, .5}, {1024, 18, .5}, {512, 36, .5},
    };
    std::vector<double> best(static_cast<std::size_t>(width) + 1,
                             std::numeric_limits<double>::infinity());
    best[0] = 0;
    for (int w = 1; w <= width; ++w) {
        for (const Aspect& a : aspects) {
            const double column = static_cast<double>((depth + a.depth - 1) / a.depth) * a.cost;
            const double c = best[static_cast<std::size_t>(std::max(0, w - a.width))] + column;
            best[static_cast<std::size_t>(w)] = std::min(best[static_cast<std::size_t>(w)], c);
        }
    }
    return best[static_cast<std::size_t>(width)];
}

std::vector<BlockCost> estimate_resources(const SocConfig& cfg) {
    std::vector<BlockCost> out;
    out.push_back(capture(cfg, "L"));
    if (cfg.binocular()) out.push_back(capture(cfg, "R"));
    out.push_back(rectifier(cfg));
    out.push_back(detector(cfg));
    out.push_back(descriptor(cfg));
    out.push_back(multi_buffer(cfg));
    out.push_back(match_executor(cfg));
    out.push_back(tx_fifo(cfg));
    out.push_back(dma(cfg));
    return out;
}

Resources total(const std::vector<BlockCost>& blocks) {
    Resources t;
    for (const BlockCost& b : blocks) t += b.r;
    return t;
}

const BlockCost& find_block(const std::vector<BlockCost>& blocks, const std::string& block) {
    for (const BlockCost& b : blocks) {
        if (b.block == block) return b;
    }
    throw std::out_of_range("no resource block '" + block + "'");
}

Resources matcher(const std::vector<BlockCost>& blocks) {
    return find_block(blocks, "multi_buffer").r + find_block(blocks, "match_executor").r;
}

std::vector<std::string> exceeded(const Resources& used, const Device& device) {
    std::vector<std::string> out;
    const Resources& c = device.capacity;
    if (used.lut + used.lutram > c.lut) out.push_back("lut");
    if (used.lutram > c.lutram) out.push_back("lutram");
    if (used.ff > c.ff) out.push_back("ff");
    if (used.bram > c.bram) out.push_back("bram");
    if (used.dsp > c.dsp) out.push_back("dsp");
    return out;
}

}  // namespace binofeat::model
