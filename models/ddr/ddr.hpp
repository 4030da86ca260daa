// The memory path from the PL to DDR, as its masters see it. Every AXI master (captures,
// rectifier, DMA, processor) binds to one multi-port target socket, each binding a port declared
// with add_port(). A standard TLM-2.0 base-protocol target: transactions are generic payloads;
// the AxiAttributes and AxiTiming extensions are used when present and ignorable otherwise, so an
// external DRAM simulator (DRAMSys, say) with a base-protocol target socket can take this
// module's place (docs/ddr.md). The memory holds real bytes.
//
// `Ddr` is what every timing model shares: the memory's bytes and the address check, the
// base-protocol checks, the data move (byte enables honoured on writes), the port list and the
// common figures. A timing model is a subclass, made by make_ddr() from `ddr.model`:
// - Ddr3Memory (`ddr3`, the default, ddr3_memory.hpp): the Zynq-7000 path of a ZC706, HP ports
//   with their own channels, an in-order controller and a DDR3 device;
// - IdealDdr (`ideal`, ideal_ddr.hpp): one server of `ddr.bytes_per_cycle` and a fixed latency.
//
// Every transaction passes through Ddr::b_transport, which tells an attached DdrObserver about
// each one the controller takes (observe()): once when it is handed over, once when the model
// has given its response time. binofeat-sim's --ddr-trace writes them (sc_main/ddr_trace.hpp);
// without an observer the hook costs a test of a null pointer.
#pragma once

#include <tlm_utils/multi_passthrough_target_socket.h>

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <systemc>
#include <tlm>
#include <vector>

#include "common/address_map.hpp"
#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "ddr_config.hpp"

namespace binofeat::model {

// The shape of the HP ports (and the processor's port) the masters see: ddr.beat_bytes,
// ddr.burst_beats, ddr.outstanding.
AxiPort axi_port(const DdrConfig& cfg);

// One transaction the controller took, as its port handed it over and as the model answered it.
// Times are in ps from zero and in PL cycles.
struct DdrTransaction {
    std::uint64_t sequence = 0;  // the order in which the ports handed them over, from 0
    std::uint64_t time_ps = 0;   // the call's time plus its annotated delay: the request's start
    std::uint64_t cycle = 0;     // the PL edge at or after time_ps: when the model has it
    // The delta cycle of the call within its time step (sc_delta_count_at_current_time()):
    // same-cycle requests form one arbitration round or several by it (arbitration.hpp).
    std::uint64_t delta = 0;
    std::string_view port, master;  // the port (S_AXI_HP0..3, cpu) and the master on it
    bool has_id = false;            // the master attached AxiAttributes
    unsigned id = 0;                // its AXI ID
    bool write = false;
    std::uint64_t address = 0;
    unsigned bytes = 0;
    // The response (set for responded()): the time the model gave it, when the master may take it.
    std::uint64_t response_ps = 0;
    std::uint64_t response_cycle = 0;
};

// What watches the memory path's transactions (Ddr::observe). requested() comes in `sequence`
// order; responded() when the timing model returns the transaction with its response time, which
// may be in a different order (a write waits for its port's write channel, a read does not). A
// transaction still waiting for the model when the simulation ends gets no responded().
class DdrObserver {
  public:
    virtual ~DdrObserver() = default;
    virtual void requested(const DdrTransaction& t) = 0;
    virtual void responded(const DdrTransaction& t) = 0;
};

class Ddr : public sc_core::sc_module {
  public:
    tlm_utils::multi_passthrough_target_socket<Ddr> axi;

    ~Ddr() override;

    // Declares the port the next binding of `axi` uses: its Zynq name (S_AXI_HP0..3, or the
    // processor's port) and the master on it. The binding order is the port's priority.
    void add_port(const std::string& port, const std::string& master);
    // Writes bytes into memory before the run (what a boot loader would have put there).
    void preload(std::uint64_t address, const std::vector<std::uint8_t>& bytes);
    // The memory path's figures for stats.json over [0, end): the bytes moved and the busy time,
    // then the timing model's own (add_figures).
    nlohmann::ordered_json figures(const sc_core::sc_time& end) const;
    // Tells `observer` (null: nobody) about every transaction from now on; it outlives the
    // simulation.
    void observe(DdrObserver* observer) { observer_ = observer; }

  protected:
    Ddr(sc_core::sc_module_name name, const Clock& pl, const DdrConfig& cfg, const AddressMap& map,
        Stats& stats, Tracer& tracer);

    // One burst that passed the checks, as a timing model takes it.
    struct Burst {
        int port = 0;
        unsigned id = 0;  // the AXI ID: orders one port's same-cycle requests
        std::uint64_t address = 0;
        std::uint64_t arrival = 0;  // the PL cycle the model has the request
        unsigned length = 0;
        bool write = false;
        bool granted = false;  // its arbitration round has been granted (arbitration.hpp)
        sc_core::sc_event* returned = nullptr;  // what its process waits on meanwhile
    };
    struct Port {
        std::string name, master;
    };

    // The timing model: waits as the burst's handshakes do, sets `delay` to the time from the
    // return to the response (and AxiTiming's data_end when present), and returns when the
    // burst's data starts to move (a kernel time value, for the DDR traffic over time).
    virtual std::uint64_t transact(const Burst& burst, tlm::tlm_generic_payload& p,
                                   sc_core::sc_time& delay) = 0;
    // The AXI rules the model enforces beyond the base protocol's: false if the burst breaks
    // one (the target answers TLM_BURST_ERROR_RESPONSE).
    virtual bool burst_allowed(const tlm::tlm_generic_payload&) const { return true; }
    // Called by add_port() once port number ports().size() - 1 has been declared.
    virtual void port_added(const Port&) {}
    // The model's own figures, after the common ones.
    virtual void add_figures(nlohmann::ordered_json& j, const sc_core::sc_time& end) const = 0;

    // Shows a burst's data moving on the read or write probe from `from` to `to`.
    void trace_data(const Burst& burst, const sc_core::sc_time& from, const sc_core::sc_time& to);
    const std::vector<Port>& ports() const { return ports_; }
    std::uint64_t bytes_moved() const { return bytes_read_ + bytes_written_; }

    const Clock& pl_;
    const DdrConfig cfg_;
    Stats& stats_;
    Tracer& tracer_;
    // The memory's busy time (stats.json's `ddr` stage); each model says what busy means.
    Activity& activity_;

  private:
    void b_transport(int port, tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    // The base-protocol checks, then burst_allowed(); on failure sets the response status.
    bool check(tlm::tlm_generic_payload& p) const;
    std::uint8_t* locate(std::uint64_t address, unsigned length);
    void move_data(tlm::tlm_generic_payload& p, std::uint8_t* mem);
    // The observer's record of a burst as it is handed over (`delay`: the annotated one).
    DdrTransaction describe(const Burst& burst, const tlm::tlm_generic_payload& p,
                            const sc_core::sc_time& delay);

    std::vector<std::uint8_t> frames_, results_, luts_;
    std::vector<Port> ports_;
    std::uint64_t bytes_read_ = 0, bytes_written_ = 0;
    Probe reading_, writing_;
    DdrObserver* observer_ = nullptr;
    std::uint64_t observed_ = 0;  // transactions described to the observer
};

// The timing model `cfg.model` chooses (ddr3 or ideal), under the instance name `name`.
std::unique_ptr<Ddr> make_ddr(sc_core::sc_module_name name, const Clock& pl, const DdrConfig& cfg,
                              const AddressMap& map, Stats& stats, Tracer& tracer);

}  // namespace binofeat::model
