// The fabric primitives every block's resource estimate is built from (plain C++, no SystemC):
// adders, compares, multiplexers, counters, delay lines and SRLs, FIFOs, DSP48E1 tiles, AXI4
// masters and stream handshakes, each costed by a per-primitive constant. Two of the constants
// are calibrated against the paper's Table 1 among the values the fabric allows; the others
// follow from the 7-series primitives (docs/resources.md, "Primitive costs and calibration
// constants"). Also the words that cross blocks (the key-point record, the Tx word).
#pragma once

#include <cstdint>
#include <map>
#include <set>

#include "algorithm/feature.hpp"
#include "common/resources.hpp"

namespace binofeat::model::fabric {

inline constexpr double kLutPerAddBit = 1.0;  // carry-chain adder/subtractor: one LUT per bit
inline constexpr double kLutPerCmpBit = 0.5;  // calibrated (0.5..1): LUT6_2 + CARRY4, two bit pairs
inline constexpr int kSrlMinRun = 2;       // calibrated (2..3): untapped stages packed into an SRL
inline constexpr int kSrlDepth = 32;       // SRLC32E
inline constexpr int kFifoFlagBits = 2;    // a FIFO's empty/full flags (a LUT and a FF each)
inline constexpr int kDspA = 25;           // DSP48E1 A port (signed)
inline constexpr int kDspB = 18;           // B port (signed)
inline constexpr int kDspChunk = 17;       // cascade shift: lower chunks are 17-bit unsigned
inline constexpr int kDspP = 48;           // accumulator width
inline constexpr int kDspLatency = 3;      // AREG/BREG, MREG, PREG; +1 per cascaded tile
inline constexpr int kAxiAddrBits = 32;    // AXI address
inline constexpr int kAxiChannelLut = 12;  // AW/W/B (or AR/R) handshake FSM
inline constexpr int kAxiChannelFf = 8;
inline constexpr int kHandshakeLut = 10;  // an AXI-Stream valid/ready stage with stall
inline constexpr int kHandshakeFf = 4;

// Words that cross blocks: the key-point record (descriptor, x and y of soc.coordinate_bits;
// docs/formats.md), 148 bits with the paper's 10-bit coordinates, and a Tx FIFO word (match
// executor -> Tx FIFO -> DMA).
inline constexpr int record_bits(int coordinate_bits) {
    return kBriefPairs + 2 * coordinate_bits;
}
inline constexpr int kTxWordBits = 64;

// Bits of an unsigned value 0..v (at least 1).
int unsigned_bits(std::uint64_t v);
// Address bits of a memory of `depth` words.
int address_bits(std::uint64_t depth);

Resources logic_luts(double n);
Resources flip_flops(double n);
// A w-bit adder/subtractor, registered or not.
Resources adder(int w, bool registered = true);
// n magnitude compares of w bits (combinational; results registered separately).
Resources compares(int n, int w);
// LUTs per bit of an n:1 multiplexer: a LUT6 is a 4:1 mux, F7/F8 widen it to 16:1 for free; a
// 2:1 mux of two bits shares one LUT6_2.
double mux_luts(int n);
// An n:1 multiplexer of w bits.
Resources mux(int n, int w);
// A counter of w bits: an incrementer and its register.
Resources counter(int w);
// A d-stage delay of w bits: the last stage is a flip-flop, the stages before it an SRL when
// there are at least kSrlMinRun of them (Vivado's SRL + FF), else flip-flops.
Resources delay_line(int d, int w);
// Column registers of a window: per row, a chain from the line-memory output through the tap
// delays (delay 0 is the memory's own output register).
Resources column_chains(const std::map<int, std::set<int>>& row_delays, int w);
// A BRAM FIFO's control ("the Shift Register is built with block RAMs and FIFOs"): write and
// read pointers (incrementers) and the empty/full flags.
Resources fifo_control(std::uint64_t depth);
// A BRAM FIFO: the memory and its control.
Resources bram_fifo(std::uint64_t depth, int width);
// A dual-clock FIFO's control: pointers, their Gray copies and `sync_stages`-stage
// synchronisers.
Resources dual_clock_fifo_control(std::uint64_t depth, int sync_stages);
// DSP48E1 slices of a signed a x b multiply: the operand on B is cut into a signed top chunk of
// up to 18 bits and 17-bit unsigned lower chunks, likewise on A (25-bit top); the partial
// products are summed in the P cascade. The cheaper orientation is taken.
int dsp_tiles(int a, int b);
// Pipeline stages of a multiply of `tiles` DSP tiles.
int dsp_latency(int tiles);
// An AXI4 master (one direction): address register and incrementer, burst beat counter,
// outstanding-burst counter, channel handshakes, the data register of one beat.
Resources axi_master(const AxiPortShape& port);
// An AXI-Stream valid/ready stage with stall.
Resources stream_handshake();

}  // namespace binofeat::model::fabric
