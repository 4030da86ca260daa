// The ARM's own figures in stats.json (models/common/figures.hpp).
#include "arm_config.hpp"
#include "common/figures.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const ArmConfig&) {
    registry.add("stages.arm.stalled_cycles.ethernet_queue", "cycles",
                 "the software waited for room in the MAC's transmit queue", "arm");
}

}  // namespace binofeat::model
