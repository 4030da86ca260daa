#include "tx_fifo/tx_fifo_resources.hpp"

#include <algorithm>

#include "common/resource_primitives.hpp"

namespace binofeat::model {

using namespace fabric;

BlockCost tx_fifo_resources(const TxFifoConfig& cfg) {
    const std::uint64_t depth = static_cast<std::uint64_t>(std::max(1, cfg.depth));
    return {"tx_fifo", bram_fifo(depth, kTxWordBits) + stream_handshake(),
            std::to_string(depth) + " x " + std::to_string(kTxWordBits) + " b BRAM FIFO"};
}

}  // namespace binofeat::model
