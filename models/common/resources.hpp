// FPGA resource model of the PL blocks (plain C++, no SystemC): LUTs as logic, LUTs as memory,
// flip-flops, 36 Kb block RAMs and DSP48E1 slices of every block, each a formula of the sizes
// that dimension the hardware (image width and height, the integral word, the box filters and
// BRIEF pattern, the fixed-point format, line-buffer depths, record capacity, match cores).
// This header holds the model's types and the device; each block's estimate is
// models/<block>/<block>_resources.hpp, built from the fabric primitives of
// common/resource_primitives.hpp (per-primitive costs calibrated once against the paper's
// Table 1 at the paper preset), and sc_main/soc_resources.cpp puts the SoC's rows together.
// docs/resources.md derives every formula and gives the side-by-side table.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace binofeat::model {

struct SocConfig;  // sc_main/soc_config.hpp

// One block's cost.
struct Resources {
    double lut = 0;     // LUTs as logic
    double lutram = 0;  // LUTs as memory (distributed RAM / SRL)
    double ff = 0;
    double bram = 0;  // in 36 Kb blocks; a half is an 18 Kb block
    double dsp = 0;   // DSP48E1 slices

    Resources& operator+=(const Resources& o);
    Resources& operator*=(double k);
};
Resources operator+(Resources a, const Resources& b);
Resources operator*(Resources a, double k);

struct BlockCost {
    std::string block;
    Resources r;
    std::string basis;  // one line: what the figure counts
};

// The shape of the AXI port (an HP port, ddr.*) a block's master sits on, as its estimate needs
// it: the data width, the longest burst and the bursts in flight.
struct AxiPortShape {
    int beat_bytes = 8;
    int burst_beats = 16;
    int outstanding = 8;
};

// A device's capacity. `lut` is every LUT (logic or memory); `lutram` the LUTs that can be
// memory (SLICEM). Vivado's "LUT as logic" may use all of `lut`.
struct Device {
    std::string part;
    Resources capacity;
};
// XC7Z045 (DS190): 218,600 LUTs (54,650 slices), 70,400 of them in SLICEMs, 437,200 FFs,
// 545 RAMB36 (19.2 Mb), 900 DSP48E1. The paper's 148,200 "LUT as logic" is 218,600 - 70,400,
// the SLICEL LUTs only; the model uses 218,600.
Device xc7z045();

// The sum of the rows.
Resources total(const std::vector<BlockCost>& blocks);
// The row named `block`; throws std::out_of_range if absent.
const BlockCost& find_block(const std::vector<BlockCost>& blocks, const std::string& block);

// The columns in which `used` exceeds the device ("lut" counts logic + memory LUTs against all
// LUTs); empty if it fits. The model reports; the caller decides what an overflow means.
std::vector<std::string> exceeded(const Resources& used, const Device& device);

// BRAM36 blocks for a memory of `depth` words of `width` bits, packed the way Vivado would:
// the memory is cut into columns, each one RAMB36 or RAMB18 aspect ratio (TDP 32Kx1 ... 1Kx36
// and 16Kx1 ... 1Kx18, SDP 512x72 and 512x36) cascaded in depth as needed, and the cheapest
// set of columns is taken (18 Kb halves where they suffice). 1024x148 -> 4.5, 640x27 -> 1.
double bram36_for(std::uint64_t depth, int width);

// The SoC's rows (sc_main/soc_resources.cpp), in data-flow order: capture_L, capture_R
// (binocular only), rectifier, feature_extractor.detector, feature_extractor.descriptor,
// multi_buffer, match_executor, tx_fifo, dma. Each is its block's estimate, given its own
// configuration and the facts of the SoC it needs. With feature_extractor.count == 2 the extractor
// rows are two datapaths.
std::vector<BlockCost> estimate_resources(const SocConfig& cfg);
// Table 1's "matcher": multi_buffer + match_executor (the Tx FIFO is not in it, see docs).
Resources matcher(const std::vector<BlockCost>& blocks);

}  // namespace binofeat::model
