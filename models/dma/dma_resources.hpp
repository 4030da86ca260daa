// The DMA's FPGA resources (plain C++, no SystemC; docs/resources.md).
#pragma once

#include "common/resources.hpp"
#include "dma/dma_config.hpp"

namespace binofeat::model {

// Row "dma": the AXI4 write master on the HP `port`, the result ring's pointer and wrap over
// `cfg.ring_bytes`, the burst counter, the stream input and the status registers.
BlockCost dma_resources(const DmaConfig& cfg, const AxiPortShape& port);

}  // namespace binofeat::model
