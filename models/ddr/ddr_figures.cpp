// The memory path's own figures in stats.json (models/common/figures.hpp, docs/ddr.md).
#include "common/figures.hpp"
#include "ddr_config.hpp"

namespace binofeat::model {

namespace {

void register_device_figures(FigureRegistry& registry, const char* block) {
    const std::string d = "ddr.device.";
    registry.add(d + "part", "", "ddr3: the DDR3 part of the timing file", block);
    registry.add(d + "peak_MBps", "MB/s", "ddr3: 2 x data bytes per tCK", block);
    registry.add(d + "data_MBps", "MB/s", "ddr3: bytes moved / simulated time", block);
    registry.add(d + "data_bus_utilisation", "",
                 "ddr3: time the DRAM data bus carries data / simulated time", block);
    registry.add(d + "efficiency", "",
                 "ddr3: data-bus time / time the controller had work (the streaming efficiency "
                 "under saturation)",
                 block);
    registry.add(d + "refreshes", "refreshes", "ddr3: refresh commands", block);
    registry.add(d + "refresh_share", "", "ddr3: refreshes x tRFC / simulated time", block);
    registry.add(d + "row_hits", "bursts", "ddr3: column bursts that found their row open", block);
    registry.add(d + "row_misses", "bursts", "ddr3: column bursts that found their bank closed",
                 block);
    registry.add(d + "row_conflicts", "bursts", "ddr3: column bursts that found another row open",
                 block);
    registry.add(d + "row_hit_rate", "", "ddr3: row hits / column bursts", block);
    registry.add(d + "page_policy", "", "ddr3: open or closed page", block);
    registry.add(d + "address_mapping", "", "ddr3: how addresses map to row, bank, column", block);
}

void register_port_figures(FigureRegistry& registry, const char* block) {
    const std::string p = "ddr.ports.<port>.";
    registry.add(p + "master", "", "ddr3: the AXI master on the port (S_AXI_HP0..3, cpu)", block);
    registry.add(p + "bytes_read", "bytes", "ddr3: bytes the port read", block);
    registry.add(p + "bytes_written", "bytes", "ddr3: bytes the port wrote", block);
    registry.add(p + "MBps", "MB/s", "ddr3: both directions / simulated time", block);
    registry.add(p + "peak_MBps", "MB/s", "ddr3: ddr.beat_bytes x PL clock, per channel", block);
    registry.add(p + "read_channel_utilisation", "",
                 "ddr3: cycles beats cross the read channel / simulated cycles", block);
    registry.add(p + "write_channel_utilisation", "",
                 "ddr3: cycles beats cross the write channel / simulated cycles", block);
    registry.add(p + "transactions", "bursts", "ddr3: bursts the port carried", block);
    const std::string l = p + "latency_cycles.";
    const char* latency =
        "ddr3: a burst's latency (a read from arrival, a write from its first "
        "beat on the write channel, to the response)";
    registry.add(l + "samples", "bursts", std::string(latency) + ": how many", block);
    for (const char* statistic : {"mean", "p50", "p95", "p99", "max"})
        registry.add(l + statistic, "cycles", std::string(latency) + ": " + statistic, block);
    registry.add(p + "row_hit_rate", "", "ddr3: the port's row hits / column bursts", block);
}

}  // namespace

void register_figures(FigureRegistry& registry, const DdrConfig&) {
    const char* block = "ddr";
    registry.add("ddr.model", "", "the timing model: ddr3 or ideal (ddr.model)", block);
    registry.add("ddr.bytes_read", "bytes", "bytes read from DDR", block);
    registry.add("ddr.bytes_written", "bytes", "bytes written to DDR", block);
    registry.add("ddr.busy_cycles", "cycles",
                 "cycles with a burst between the controller taking it and its last data beat "
                 "(ideal: the server's busy cycles)",
                 block);
    registry.add("ddr.utilisation", "", "busy cycles / simulated cycles", block);
    registry.add("ddr.bytes_per_cycle", "B/cycle", "ideal: the server's bandwidth", block);
    register_device_figures(registry, block);
    register_port_figures(registry, block);
    registry.add("ddr_timeline.bin_cycles", "cycles", "the width of a DDR traffic bin", block);
    registry.add("ddr_timeline.bytes[]", "bytes", "bytes moved per bin (bandwidth over time)",
                 block);
}

}  // namespace binofeat::model
