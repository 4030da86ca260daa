// The configuration of the capture block: its line FIFO and clock-domain crossing
// (docs/parameters.md).
#pragma once

#include "common/registration.hpp"

namespace binofeat::model {

struct CaptureConfig {
    int fifo_lines = 2;  // line FIFO between DVP and AXI
    int cdc_cycles = 2;  // PL cycles to cross from the pixel clock
};

// Binds the fields to the `capture.*` parameters.
void register_params(ParamTable& t, CaptureConfig& c);
// Describes the block's own figures of stats.json (capture_figures.cpp).
void register_figures(FigureRegistry& registry, const CaptureConfig& c);

}  // namespace binofeat::model
