#include "dma/dma_resources.hpp"

#include <algorithm>

#include "common/resource_primitives.hpp"

namespace binofeat::model {

using namespace fabric;

BlockCost dma_resources(const DmaConfig& cfg, const AxiPortShape& port) {
    const int ring_address_bits =
        address_bits(static_cast<std::uint64_t>(std::max(1, cfg.ring_bytes)));
    Resources r = axi_master(port);
    r += counter(ring_address_bits) + compares(1, ring_address_bits) +
         flip_flops(kAxiAddrBits + ring_address_bits);  // ring pointer, wrap; base, size
    r += counter(unsigned_bits(static_cast<std::uint64_t>(port.burst_beats))) + stream_handshake();
    r += flip_flops(kAxiAddrBits) + logic_luts(10);  // status / frame-done registers
    return {"dma", r, "AXI4 write master, " + std::to_string(cfg.ring_bytes) + "-byte ring"};
}

}  // namespace binofeat::model
