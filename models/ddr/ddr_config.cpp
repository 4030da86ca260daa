#include "ddr_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, DdrConfig& c) {
    t.add("ddr.model", &c.model, {"ddr3", "ideal"},
          "ddr3: Zynq HP ports, DDR controller and a DDR3 device with banks, JEDEC timing and "
          "refresh; ideal: one bandwidth counter (ddr.bytes_per_cycle)");
    t.add_path("ddr.timing", &c.timing,
               "ddr3: DDR3 timing file (configs/ddr3/*.cfg); empty: the ZC706's DDR3-1066 x32");
    t.add("ddr.beat_bytes", &c.beat_bytes, 1, 128, "bytes",
          "AXI data width (ddr3: of each HP port, a power of two)");
    t.add("ddr.burst_beats", &c.burst_beats, 1, 256, "beats",
          "AXI burst length (ddr3: at most 16, AXI3)");
    t.add("ddr.bytes_per_cycle", &c.bytes_per_cycle, 0.01, 1024, "B/cycle",
          "ideal: DDR controller bandwidth at the PL clock");
    t.add("ddr.latency_cycles", &c.latency_cycles, 0, 100000, "cycles",
          "fixed latency of the interconnect and controller per transaction (ideal: the whole "
          "latency; ddr3: on top of the device's command timing)");
    t.add("ddr.outstanding", &c.outstanding, 1, 256, "bursts",
          "bursts one AXI master may have waiting for their response");
}

}  // namespace binofeat::model
