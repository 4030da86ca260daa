#include "rectifier/rectifier_resources.hpp"

#include <algorithm>

#include "common/resource_primitives.hpp"

namespace binofeat::model {

using namespace fabric;

BlockCost rectifier_resources(const RectifierConfig& cfg, int width, int height, int lanes,
                              int cameras, const AxiPortShape& port) {
    const bool calibrated = !cfg.calib.empty();
    const int field_bits = [&] {  // lut_field_bits of models/rectifier/rectifier.cpp, re-derived
        const std::uint64_t largest = static_cast<std::uint64_t>(std::max(width, height) - 1)
                                      << cfg.frac_bits;
        return unsigned_bits(largest) + 1;  // and a sign bit for the outside marker
    }();
    const int entry_bits = 2 * field_bits;
    const int entry_bytes = (entry_bits + 7) / 8;
    Resources lane;
    // Line buffer in four banks (row parity x column parity): a 2x2 neighbourhood reads one
    // pixel from each bank per clock.
    const std::uint64_t bank =
        static_cast<std::uint64_t>((cfg.line_buffer_lines + 1) / 2) * ((width + 1) / 2);
    const int bank_address_bits = address_bits(bank);
    lane.bram += 4 * bram36_for(bank, 8);
    lane += adder(bank_address_bits) * 4 + counter(bank_address_bits);  // four reads, the write
    lane += flip_flops(2.0 * field_bits) + compares(2, field_bits);     // LUT entry, outside test
    lane += compares(1, unsigned_bits(static_cast<std::uint64_t>(height))) +
            counter(unsigned_bits(height));
    const int f = cfg.frac_bits;
    lane.dsp += 4 * dsp_tiles(9, f + 2) + 2 * dsp_tiles(8 + f + 1, f + 2);  // bilinear, 6 products
    lane += flip_flops(4 * 8 + 2 * f + 8);  // neighbours, fractions, output pixel
    lane += stream_handshake();
    lane +=
        flip_flops(8.0 * port.beat_bytes) + mux(port.beat_bytes / 2, 16);  // beat to pixel pairs
    const bool lut_ddr = calibrated && cfg.map == "lut_ddr";
    const bool lut_bram = calibrated && cfg.map == "lut_bram";
    std::string lut_basis = "identity map: no table";
    if (lut_ddr) {
        const std::uint64_t depth = static_cast<std::uint64_t>(cfg.lut_fifo_rows) * width;
        lane += bram_fifo(depth, entry_bits);
        lane += flip_flops(2.0 * 8 * port.beat_bytes) +
                mux(2 * port.beat_bytes * 8 / entry_bits + 1, entry_bits);  // beat-to-entry gearbox
        lut_basis = "LUT FIFO " + std::to_string(cfg.lut_fifo_rows) + " rows x " +
                    std::to_string(entry_bytes) + " B per lane";
    }
    Resources r = lane * lanes;
    r += axi_master(port);               // frame read engine
    if (lut_ddr) r += axi_master(port);  // LUT engine
    if (lut_bram) {
        const std::uint64_t entries = static_cast<std::uint64_t>(width) * height;
        r.bram += cameras * bram36_for(entries, entry_bits);
        r += counter(address_bits(entries)) * lanes;
        lut_basis = "both tables on chip: " + std::to_string(cameras) + " x " +
                    std::to_string(entries) + " x " + std::to_string(entry_bits) + " b";
    }
    return {"rectifier", r,
            std::to_string(lanes) + " lane(s): " + std::to_string(cfg.line_buffer_lines) +
                "-line buffer in 4 banks, bilinear (6 products), " + lut_basis};
}

}  // namespace binofeat::model
