// The configuration of the ARM software: clock and the costs of its interrupt, packet and result
// handling (docs/parameters.md).
#pragma once

#include "common/registration.hpp"

namespace binofeat::model {

struct ArmConfig {
    double clock_mhz = 667;
    int irq_latency_cycles = 300;  // interrupt entry, ARM cycles
    int per_packet_cycles = 1500;  // software cost per UDP packet, ARM cycles
    int per_result_cycles = 4;     // per result word copied into a packet, ARM cycles
    int reg_access_cycles = 8;     // AXI-Lite access, PL cycles
};

// Binds the fields to the `arm.*` parameters.
void register_params(ParamTable& t, ArmConfig& c);
// Describes the block's own figures of stats.json (arm_figures.cpp).
void register_figures(FigureRegistry& registry, const ArmConfig& c);

}  // namespace binofeat::model
