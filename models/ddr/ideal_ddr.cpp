#include "ddr/ideal_ddr.hpp"

#include <algorithm>
#include <cmath>

namespace binofeat::model {

IdealDdr::IdealDdr(sc_core::sc_module_name name, const Clock& pl, const DdrConfig& cfg,
                   const AddressMap& map, Stats& stats, Tracer& tracer)
    : Ddr(name, pl, cfg, map, stats, tracer), round_([this](Request& r) { grant(r); }) {}

void IdealDdr::grant(Request& r) {
    r.start = std::max(r.arrival, next_free_);
    r.occupancy = static_cast<std::uint64_t>(std::ceil(r.length / cfg_.bytes_per_cycle));
    next_free_ = r.start + r.occupancy;
    // Traced in the server's order (as Ddr3Memory does).
    trace_data(r, pl_.at(r.start), pl_.at(next_free_));
}

// In cycles and kernel time values (Clock::value_at); an sc_time only for what leaves the model:
// the delays, and a traced probe's edges.
std::uint64_t IdealDdr::transact(const Burst& burst, tlm::tlm_generic_payload& p,
                                 sc_core::sc_time& delay) {
    Request r(burst);
    round_.join(r);
    const std::uint64_t start = r.start, end = r.start + r.occupancy;
    const std::uint64_t done = end + static_cast<std::uint64_t>(cfg_.latency_cycles);
    activity_.add(pl_.value_at(start), pl_.value_at(end));
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    delay = pl_.at(done) - now;
    if (auto* timing = p.get_extension<AxiTiming>()) timing->data_end = pl_.at(end) - now;
    return pl_.value_at(start);
}

void IdealDdr::add_figures(nlohmann::ordered_json& j, const sc_core::sc_time&) const {
    j["bytes_per_cycle"] = cfg_.bytes_per_cycle;
}

}  // namespace binofeat::model
