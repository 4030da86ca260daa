// The `ideal` timing model (ddr.model=ideal): one server for every port. A burst of B bytes
// starts at max(arrival, server free) and occupies the server ceil(B / ddr.bytes_per_cycle) PL
// cycles; its response comes ddr.latency_cycles after that. Same-cycle requests go by port
// priority (arbitration.hpp). No port channels, no AXI3 checks, no per-port figures; AxiTiming
// reports the end of the occupancy. The memory is busy while the server is occupied.
#pragma once

#include <cstdint>

#include "ddr/arbitration.hpp"
#include "ddr/ddr.hpp"

namespace binofeat::model {

class IdealDdr final : public Ddr {
  public:
    IdealDdr(sc_core::sc_module_name name, const Clock& pl, const DdrConfig& cfg,
             const AddressMap& map, Stats& stats, Tracer& tracer);

  private:
    struct Request : Burst {
        explicit Request(const Burst& b) : Burst(b) {}
        std::uint64_t start = 0, occupancy = 0;  // PL cycles, set at the grant
    };
    std::uint64_t transact(const Burst& burst, tlm::tlm_generic_payload& p,
                           sc_core::sc_time& delay) override;
    void add_figures(nlohmann::ordered_json& j, const sc_core::sc_time& end) const override;
    void grant(Request& r);

    ArbitrationRound<Request> round_;
    std::uint64_t next_free_ = 0;  // the first cycle the server is free
};

}  // namespace binofeat::model
