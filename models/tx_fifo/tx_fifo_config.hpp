// The configuration of the Tx FIFO between the match executor and the DMA (docs/parameters.md).
#pragma once

#include "common/registration.hpp"

namespace binofeat::model {

struct TxFifoConfig {
    int depth = 512;  // 64-bit result words
};

// Binds the fields to the `tx_fifo.*` parameters.
void register_params(ParamTable& t, TxFifoConfig& c);
// Describes the block's own figures of stats.json (tx_fifo_figures.cpp).
void register_figures(FigureRegistry& registry, const TxFifoConfig& c);

}  // namespace binofeat::model
