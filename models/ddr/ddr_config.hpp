// The configuration of the memory path: which timing model, the AXI ports, the controller and
// device (docs/parameters.md).
#pragma once

#include <string>

#include "common/registration.hpp"

namespace binofeat::model {

struct DdrConfig {
    std::string model = "ddr3";   // or "ideal" (one bandwidth counter)
    std::string timing;           // ddr3: DDR3 timing file; empty: the built-in ZC706 part
    int beat_bytes = 8;           // AXI data width (ddr3: the HP ports' width)
    int burst_beats = 16;         // AXI burst length (ddr3: at most 16, AXI3)
    double bytes_per_cycle = 16;  // ideal: DDR controller bandwidth at the PL clock
    int latency_cycles = 30;      // fixed latency of interconnect and controller (PL cycles)
    int outstanding = 8;          // bursts one master may have in flight
    bool ddr3() const { return model == "ddr3"; }
};

// Binds the fields to the `ddr.*` parameters.
void register_params(ParamTable& t, DdrConfig& c);
// Describes the memory path's own figures of stats.json (ddr_figures.cpp).
void register_figures(FigureRegistry& registry, const DdrConfig& c);

}  // namespace binofeat::model
