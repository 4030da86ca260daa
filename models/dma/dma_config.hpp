// The configuration of the DMA: the DDR result ring (docs/parameters.md).
#pragma once

#include "common/registration.hpp"

namespace binofeat::model {

struct DmaConfig {
    int ring_bytes = 1 << 20;  // DDR result ring the ARM reads from
};

// Binds the fields to the `dma.*` parameters.
void register_params(ParamTable& t, DmaConfig& c);
// Describes the block's own figures of stats.json (dma_figures.cpp).
void register_figures(FigureRegistry& registry, const DmaConfig& c);

}  // namespace binofeat::model
