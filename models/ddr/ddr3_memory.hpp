// The `ddr3` timing model (ddr.model=ddr3, the default): the Zynq-7000 path of a ZC706. Each
// master has its own port: an HP port (AXI3, `ddr.beat_bytes` wide at the PL clock, separate
// read and write channels, at most 16 beats a burst, no burst across 4 KB) or the processor's
// port. A write's data crosses its port's write channel at one beat per cycle (the call returns
// when the port has taken it); then the controller takes it. A read is taken at once; its data
// crosses the read channel as it comes from the device. The controller serves what it has taken
// in order of readiness, same-cycle requests by port priority (arbitration.hpp), on a DDR3 device
// with banks, row buffers, JEDEC timing and refresh (Ddr3Device, timing from a configs/ddr3
// file). Every response comes `ddr.latency_cycles` after its data phase. The memory is busy from
// when the controller takes a burst to its last data beat. docs/ddr.md has every step.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ddr/arbitration.hpp"
#include "ddr/ddr.hpp"
#include "ddr/ddr3_device.hpp"

namespace binofeat::model {

// The DDR3 timing a run uses: `ddr.timing`, or the built-in ZC706 part.
Ddr3Timing ddr3_timing(const DdrConfig& cfg);

class Ddr3Memory final : public Ddr {
  public:
    Ddr3Memory(sc_core::sc_module_name name, const Clock& pl, const DdrConfig& cfg,
               const AddressMap& map, Stats& stats, Tracer& tracer);
    ~Ddr3Memory() override;

  private:
    struct Request : Burst {
        explicit Request(const Burst& b) : Burst(b) {}
        std::uint64_t start = 0;  // the PL cycle the controller takes it
        Ddr3Access access;        // the device's answer, at the grant
        std::uint64_t read_end = 0;
    };
    struct Channels;  // a port's read and write channels, and its figures
    std::uint64_t transact(const Burst& burst, tlm::tlm_generic_payload& p,
                           sc_core::sc_time& delay) override;
    bool burst_allowed(const tlm::tlm_generic_payload& p) const override;
    void port_added(const Port& port) override;
    void add_figures(nlohmann::ordered_json& j, const sc_core::sc_time& end) const override;
    nlohmann::ordered_json device_figures(const sc_core::sc_time& end) const;
    nlohmann::ordered_json port_figures(const Port& port, const Channels& c,
                                        const sc_core::sc_time& end) const;
    // The read data's crossing of the port's read channel; returns its end (a PL cycle).
    std::uint64_t read_channel(Channels& c, const Request& r, std::uint64_t beats);
    void count_latency(Channels& c, std::uint64_t latency);

    Ddr3Device device_;
    std::vector<std::unique_ptr<Channels>> channels_;  // by port number
    ArbitrationRound<Request> round_;
};

}  // namespace binofeat::model
