// The ethernet's own figures in stats.json (models/common/figures.hpp).
#include "common/figures.hpp"
#include "ethernet_config.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const EthernetConfig&) {
    registry.add_buffer("buffers.ethernet.queue", "packets",
                        "the MAC's transmit queue, the packet on the wire included", "ethernet");
}

}  // namespace binofeat::model
