#include "match_executor/match_executor_resources.hpp"

#include <algorithm>

#include "common/resource_primitives.hpp"

namespace binofeat::model {

using namespace fabric;

namespace {

constexpr int kDistanceBits = 8;  // Hamming distance 0..128

// One match core of `coordinate_bits` records: XOR and popcount of the 128 descriptor bits, the
// best-candidate compare and registers, the threshold check, and the ratio test when it is on.
Resources match_core(bool ratio, int coordinate_bits) {
    Resources core;
    // XOR merged into the popcount's first level: a LUT6_2 counts 3 XORed bit pairs (2 bits),
    // then a tree of ripple adders; distance registered.
    int values = (kBriefPairs + 2) / 3;
    int w = 2;
    core += logic_luts(values);
    while (values > 1) {
        const int pairs = values / 2;
        core += logic_luts(kLutPerAddBit * pairs * w);
        values -= pairs;
        ++w;
    }
    core += flip_flops(kDistanceBits);
    core += compares(1, kDistanceBits);                           // new < best
    core += flip_flops(kDistanceBits + 2 * coordinate_bits + 1);  // best distance, its point, valid
    core += compares(1, kDistanceBits);                           // threshold check
    if (ratio) {
        // The ratio test: a second-best distance register and its compare, and the products
        // best x 100 and ratio x second (constant and 7-bit multipliers as shift-add adders).
        core += flip_flops(kDistanceBits) + compares(1, kDistanceBits);
        core += adder(kDistanceBits + 7, false) * 3 + compares(1, kDistanceBits + 7);
    }
    return core;
}

}  // namespace

BlockCost match_executor_resources(const MatchExecutorConfig& cfg, bool binocular,
                                   int coordinate_bits, int section_records,
                                   const MatchParams& match) {
    const int c = coordinate_bits;
    const int result_field_bits = 1 + 4 * c + kDistanceBits;  // kind, 2 points, distance
    const int n = std::max(1, cfg.cores);
    const int kinds = binocular ? 2 : 1;  // T (and S) cores per group
    const int count_bits = unsigned_bits(static_cast<std::uint64_t>(section_records));
    const bool ratio = match.ratio_percent > 0;
    const Resources core = match_core(ratio, c);
    Resources stereo_checks =
        adder(c + 1, false) * 2 + compares(2, c + 1) + flip_flops(2);  // |dy|, 0..max disp
    Resources group = flip_flops(record_bits(c)) + core * kinds;       // A register: current left i
    if (binocular) group += stereo_checks;
    Resources r = group * n;
    r += flip_flops(2.0 * c * kinds);  // candidate point, aligned to d
    // Transport: one result per cycle from the 2N cores into the Tx word.
    r += mux(n * kinds, result_field_bits) + flip_flops(kTxWordBits) +
         counter(unsigned_bits(n * kinds));
    // FSM (LOAD, RUNNING, TRANSPORT, CLEAR, idle), query and candidate counters, RUNNING DONE,
    // the last iteration's core-enable mask, the checks' threshold registers.
    r += flip_flops(5) + logic_luts(10) + counter(count_bits) * (1 + kinds) +
         compares(kinds, count_bits);
    r += logic_luts(n) + flip_flops(n);
    r += flip_flops(kDistanceBits + (c + 1) * 2) + logic_luts(10);
    r += stream_handshake();
    const bool left_right = binocular && match.left_right;
    if (left_right) {
        // The left-right check: a table of |RR| best-left indices (written by the reverse
        // pass, read at TRANSPORT), its index compare, and the pass's extra FSM state.
        r.bram += bram36_for(static_cast<std::uint64_t>(section_records), count_bits);
        r += compares(1, count_bits) + flip_flops(count_bits + 2) + logic_luts(6);
    }
    return {"match_executor", r,
            std::to_string(n) + " groups x (" + std::to_string(record_bits(c)) + "-bit A + " +
                std::to_string(kinds) +
                " cores: XOR/popcount 128, compare, distance/point registers, checks" +
                (ratio ? ", ratio test" : "") + "), FSM, " + std::to_string(n * kinds) +
                ":1 transport mux" + (left_right ? ", left-right table" : "")};
}

}  // namespace binofeat::model
