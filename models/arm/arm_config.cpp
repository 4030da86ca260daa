#include "arm_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, ArmConfig& c) {
    t.add("arm.clock_mhz", &c.clock_mhz, 1, 5000, "MHz", "processor clock");
    t.add("arm.irq_latency_cycles", &c.irq_latency_cycles, 0, 1e8, "cycles",
          "interrupt entry (processor cycles)");
    t.add("arm.per_packet_cycles", &c.per_packet_cycles, 0, 1e8, "cycles",
          "software cost per UDP packet (processor cycles)");
    t.add("arm.per_result_cycles", &c.per_result_cycles, 0, 1e6, "cycles",
          "software cost per result word (processor cycles)");
    t.add("arm.reg_access_cycles", &c.reg_access_cycles, 0, 10000, "cycles",
          "AXI-Lite register access (PL cycles)");
}

}  // namespace binofeat::model
