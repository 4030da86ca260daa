// The Tx FIFO's FPGA resources (plain C++, no SystemC; docs/resources.md).
#pragma once

#include "common/resources.hpp"
#include "tx_fifo/tx_fifo_config.hpp"

namespace binofeat::model {

// Row "tx_fifo": a BRAM FIFO of `cfg.depth` 64-bit result words and its stream handshake.
BlockCost tx_fifo_resources(const TxFifoConfig& cfg);

}  // namespace binofeat::model
