// The configuration of the Ethernet MAC: line rate, UDP payload and transmit queue
// (docs/parameters.md).
#pragma once

#include "common/registration.hpp"

namespace binofeat::model {

struct EthernetConfig {
    double rate_mbps = 1000;
    int max_payload = 1472;  // UDP payload bytes per packet
    int queue_packets = 16;  // MAC transmit queue
};

// Binds the fields to the `ethernet.*` parameters.
void register_params(ParamTable& t, EthernetConfig& c);
// Describes the block's own figures of stats.json (ethernet_figures.cpp).
void register_figures(FigureRegistry& registry, const EthernetConfig& c);

}  // namespace binofeat::model
