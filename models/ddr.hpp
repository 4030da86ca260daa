// The AXI interconnect and DDR controller. Every initiator
// (capture x2, rectifier, DMA, ARM) binds to one multi-port target socket; requests are served
// in order of arrival cycle, same-cycle requests by port (fixed priority). A burst occupies the
// controller for ceil(bytes / bytes_per_cycle) PL cycles after it starts, and its response returns
// latency_cycles after that; the delay is returned in the TLM call and the initiator waits for it.
// The memory holds real bytes.
#pragma once

#include <tlm_utils/multi_passthrough_target_socket.h>

#include <cstdint>
#include <systemc>
#include <tlm>
#include <vector>

#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "config.hpp"

namespace binofeat::model {

// Address map: the frame banks (`banks` per camera) from 0, the result ring at kResultBase.
struct AddressMap {
    std::uint64_t frame_bytes = 0;
    int banks = 2;
    std::uint64_t result_bytes = 1 << 20;
    std::uint64_t bank(int camera, int b) const {
        return (static_cast<std::uint64_t>(camera) * static_cast<std::uint64_t>(banks) +
                static_cast<std::uint64_t>(b)) *
               frame_bytes;
    }
    std::uint64_t frames_bytes() const {
        return 2 * static_cast<std::uint64_t>(banks) * frame_bytes;
    }
    static constexpr std::uint64_t kResultBase = 0x10000000;
};

class Ddr : public sc_core::sc_module {
  public:
    tlm_utils::multi_passthrough_target_socket<Ddr> axi;

    Ddr(sc_core::sc_module_name name, const Clock& pl, const AxiDdrConfig& cfg,
        const AddressMap& map, Stats& stats, Tracer& tracer);

    std::uint64_t bytes_read() const { return bytes_read_; }
    std::uint64_t bytes_written() const { return bytes_written_; }
    std::uint64_t busy_cycles() const { return busy_cycles_; }

  private:
    struct Request {
        int port = 0;
        std::uint64_t arrival = 0, start = 0, occupancy = 0;
        unsigned length = 0;
        bool granted = false;
    };
    void b_transport(int port, tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    void arbitrate();
    std::uint8_t* locate(std::uint64_t address, unsigned length);

    const Clock& pl_;
    AxiDdrConfig cfg_;
    AddressMap map_;
    Stats& stats_;
    std::vector<std::uint8_t> frames_, results_;
    std::uint64_t next_free_ = 0;  // first cycle the controller is free
    std::vector<Request*> round_;  // requests of the current arbitration round
    std::uint64_t bytes_read_ = 0, bytes_written_ = 0, busy_cycles_ = 0;
    Activity& activity_;
    Probe reading_, writing_;
};

}  // namespace binofeat::model
