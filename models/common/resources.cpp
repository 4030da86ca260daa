#include "common/resources.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "common/resource_primitives.hpp"

namespace binofeat::model {

namespace fabric {

int unsigned_bits(std::uint64_t v) {
    int b = 1;
    while (b < 64 && (std::uint64_t{1} << b) <= v) ++b;
    return b;
}

int address_bits(std::uint64_t depth) {
    return unsigned_bits(depth > 0 ? depth - 1 : 0);
}

Resources logic_luts(double n) {
    Resources r;
    r.lut = n;
    return r;
}

Resources flip_flops(double n) {
    Resources r;
    r.ff = n;
    return r;
}

Resources adder(int w, bool registered) {
    Resources r;
    r.lut = kLutPerAddBit * w;
    r.ff = registered ? w : 0;
    return r;
}

Resources compares(int n, int w) {
    return logic_luts(kLutPerCmpBit * n * w);
}

double mux_luts(int n) {
    if (n <= 1) return 0;
    if (n == 2) return 0.5;
    const int first = (n + 3) / 4;
    return first + (n > 16 ? mux_luts((n + 15) / 16) : 0);
}

Resources mux(int n, int w) {
    return logic_luts(mux_luts(n) * w);
}

Resources counter(int w) {
    return adder(w, true);
}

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

Resources column_chains(const std::map<int, std::set<int>>& row_delays, int w) {
    Resources r;
    for (const auto& [row, delays] : row_delays) {
        int previous = 0;
        for (int d : delays) {
            if (d <= 0) continue;
            r += delay_line(d - previous, w);
            previous = d;
        }
    }
    return r;
}

Resources fifo_control(std::uint64_t depth) {
    const int width = address_bits(depth);
    Resources r = counter(width) + counter(width);
    r += logic_luts(kFifoFlagBits) + flip_flops(kFifoFlagBits);
    return r;
}

Resources bram_fifo(std::uint64_t depth, int width) {
    Resources r = fifo_control(depth);
    r.bram += bram36_for(depth, width);
    return r;
}

Resources dual_clock_fifo_control(std::uint64_t depth, int sync_stages) {
    const int width = address_bits(depth);
    Resources r = counter(width) + counter(width);
    r += logic_luts(2 * width + kFifoFlagBits);                            // binary to Gray, flags
    r += flip_flops(2 * width + 2 * sync_stages * width + kFifoFlagBits);  // Gray regs, syncs
    return r;
}

int dsp_tiles(int a, int b) {
    auto on_a = [](int w) { return 1 + (std::max(0, w - kDspA) + kDspChunk - 1) / kDspChunk; };
    auto on_b = [](int w) { return 1 + (std::max(0, w - kDspB) + kDspChunk - 1) / kDspChunk; };
    return std::min(on_a(a) * on_b(b), on_a(b) * on_b(a));
}

int dsp_latency(int tiles) {
    return kDspLatency + tiles - 1;
}

Resources axi_master(const AxiPortShape& port) {
    Resources r = counter(kAxiAddrBits);
    r += counter(unsigned_bits(static_cast<std::uint64_t>(port.burst_beats)));
    r += counter(unsigned_bits(static_cast<std::uint64_t>(port.outstanding)));
    r += logic_luts(kAxiChannelLut) + flip_flops(kAxiChannelFf);
    r += flip_flops(8.0 * port.beat_bytes);
    return r;
}

Resources stream_handshake() {
    return logic_luts(kHandshakeLut) + flip_flops(kHandshakeFf);
}

}  // namespace fabric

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
