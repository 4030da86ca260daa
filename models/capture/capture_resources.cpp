#include "capture/capture_resources.hpp"

#include "common/resource_primitives.hpp"

namespace binofeat::model {

using namespace fabric;

BlockCost capture_resources(const CaptureConfig& cfg, const std::string& side, int width,
                            int height, const AxiPortShape& port) {
    const std::uint64_t depth = static_cast<std::uint64_t>(cfg.fifo_lines) * width;
    Resources r = dual_clock_fifo_control(depth, cfg.cdc_cycles);
    r.bram += bram36_for(depth, 8);
    r += flip_flops(2 * (8 + 2));  // DVP data, HREF, VSYNC, double-registered at the pins
    r += counter(unsigned_bits(static_cast<std::uint64_t>(width - 1)));
    r += counter(unsigned_bits(static_cast<std::uint64_t>(height - 1)));
    r += flip_flops(8.0 * port.beat_bytes) +
         counter(unsigned_bits(static_cast<std::uint64_t>(port.beat_bytes)));
    r += axi_master(port);
    r += stream_handshake();
    return {"capture_" + side, r,
            "DVP registers, " + std::to_string(cfg.fifo_lines) + "-line dual-clock FIFO (" +
                std::to_string(depth) + " x 8 b), pixel packer, AXI4 write master"};
}

}  // namespace binofeat::model
