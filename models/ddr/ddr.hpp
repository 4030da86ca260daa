// The memory path from the PL to DDR. Every AXI master (captures, rectifier, DMA, processor)
// binds to one multi-port target socket, each binding a port declared with add_port(). A
// standard TLM-2.0 base-protocol target: transactions are generic payloads; the AxiAttributes
// and AxiTiming extensions are used when present and ignorable otherwise, so an external DRAM
// simulator (DRAMSys, say) with a base-protocol target socket can take this module's place
// (docs/ddr.md). The memory holds real bytes.
//
// Two timing models (`ddr.model`):
// - ddr3 (default): the Zynq-7000 path of a ZC706. Each master has its own port: an HP port
//   (AXI3, `ddr.beat_bytes` wide at the PL clock, separate read and write channels, at most 16
//   beats a burst, no burst across 4 KB) or the processor's port. A write's data crosses its
//   port's write channel at one beat per cycle (the call returns when the port has taken it);
//   then the controller takes it. A read is taken at once; its data crosses the read channel as
//   it comes from the device. The controller serves what it has taken in order of readiness,
//   same-cycle requests by port priority (capture L, capture R, rectifier, DMA, processor), on
//   a DDR3 device with banks, row buffers, JEDEC timing and refresh (Ddr3Device, timing from a
//   configs/ddr3 file). Every response comes `ddr.latency_cycles` after its data phase.
// - ideal: one server. A burst occupies it ceil(bytes / ddr.bytes_per_cycle) PL cycles after
//   it starts, and its response returns ddr.latency_cycles after that.
#pragma once

#include <tlm_utils/multi_passthrough_target_socket.h>

#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <systemc>
#include <tlm>
#include <vector>

#include "common/address_map.hpp"
#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "ddr/ddr3_device.hpp"
#include "ddr_config.hpp"

namespace binofeat::model {

// The shape of the HP ports (and the processor's port) the masters see: ddr.beat_bytes,
// ddr.burst_beats, ddr.outstanding.
AxiPort axi_port(const DdrConfig& cfg);

// The DDR3 timing a run uses: `ddr.timing`, or the built-in ZC706 part.
Ddr3Timing ddr3_timing(const DdrConfig& cfg);

class Ddr : public sc_core::sc_module {
  public:
    tlm_utils::multi_passthrough_target_socket<Ddr> axi;

    Ddr(sc_core::sc_module_name name, const Clock& pl, const DdrConfig& cfg, const AddressMap& map,
        Stats& stats, Tracer& tracer);
    ~Ddr() override;

    // Declares the port the next binding of `axi` uses: its Zynq name (S_AXI_HP0..3, or the
    // processor's port) and the master on it.
    void add_port(const std::string& port, const std::string& master);
    // Writes bytes into memory before the run (what a boot loader would have put there).
    void preload(std::uint64_t address, const std::vector<std::uint8_t>& bytes);

    std::uint64_t bytes_read() const { return bytes_read_; }
    std::uint64_t bytes_written() const { return bytes_written_; }
    std::uint64_t busy_cycles() const {
        return device_ ? stats_.cycles(activity_.total_ps()) : busy_cycles_;
    }
    // The memory path's figures for stats.json: per port bandwidth, latency, row hits; the
    // device's efficiency and refresh share over [0, end).
    nlohmann::ordered_json figures(const sc_core::sc_time& end) const;

  private:
    struct Request {
        int port = 0;
        unsigned id = 0;  // the AXI ID: orders one port's same-cycle requests
        std::uint64_t address = 0;
        std::uint64_t arrival = 0, start = 0, occupancy = 0;
        unsigned length = 0;
        bool write = false;
        bool granted = false;
        Ddr3Access access;
    };
    struct Port;
    void b_transport(int port, tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    void arbitrate();
    void join_round(Request& r);
    std::uint8_t* locate(std::uint64_t address, unsigned length);
    bool check(int port, tlm::tlm_generic_payload& p);
    void move_data(tlm::tlm_generic_payload& p, std::uint8_t* mem);
    // The two timing models; each returns when the burst's data starts to move (a time value).
    std::uint64_t ideal(Request& r, tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    std::uint64_t ddr3(Request& r, tlm::tlm_generic_payload& p, sc_core::sc_time& delay);

    const Clock& pl_;
    DdrConfig cfg_;
    AddressMap map_;
    Stats& stats_;
    Tracer& tracer_;
    std::vector<std::uint8_t> frames_, results_, luts_;
    std::unique_ptr<Ddr3Device> device_;
    std::vector<std::unique_ptr<Port>> ports_;
    std::uint64_t next_free_ = 0;  // ideal: first cycle the controller is free
    std::vector<Request*> round_;  // requests of the current arbitration round
    std::uint64_t last_join_delta_ = 0, granted_delta_ = ~std::uint64_t{0};
    std::uint64_t bytes_read_ = 0, bytes_written_ = 0;
    std::uint64_t busy_cycles_ = 0;  // the ideal server's (busy_cycles() reads DDR3's activity)
    Activity& activity_;
    Probe reading_, writing_;
};

}  // namespace binofeat::model
