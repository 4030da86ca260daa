#include "ddr.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "common/axi.hpp"

namespace binofeat::model {

Ddr::Ddr(sc_core::sc_module_name name, const Clock& pl, const AxiDdrConfig& cfg,
         const AddressMap& map, Stats& stats, Tracer& tracer)
    : sc_module(name),
      axi("axi"),
      pl_(pl),
      cfg_(cfg),
      map_(map),
      stats_(stats),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))) {
    axi.register_b_transport(this, &Ddr::b_transport);
    frames_.assign(map.frames_bytes(), 0);
    results_.assign(map.result_bytes, 0);
    reading_ = tracer.probe(basename(), "read_port", 4);
    writing_ = tracer.probe(basename(), "write_port", 4);
}

std::uint8_t* Ddr::locate(std::uint64_t a, unsigned len) {
    if (a + len <= frames_.size()) return frames_.data() + a;
    if (a >= AddressMap::kResultBase && a + len <= AddressMap::kResultBase + results_.size()) {
        return results_.data() + (a - AddressMap::kResultBase);
    }
    return nullptr;
}

// Requests made in the same delta cycle form one arbitration round: the first requester to
// resume after one delta grants them all, by arrival cycle and then port number (fixed
// priority: capture L, capture R, rectifier, DMA, ARM), so the order in which SystemC happens to
// run the initiators' processes never decides who goes first.
void Ddr::arbitrate() {
    std::stable_sort(round_.begin(), round_.end(), [](const Request* a, const Request* b) {
        return a->arrival != b->arrival ? a->arrival < b->arrival : a->port < b->port;
    });
    for (Request* r : round_) {
        r->start = std::max(r->arrival, next_free_);
        r->occupancy = static_cast<std::uint64_t>(std::ceil(r->length / cfg_.bytes_per_cycle));
        next_free_ = r->start + r->occupancy;
        r->granted = true;
    }
    round_.clear();
}

void Ddr::b_transport(int port, tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    const unsigned len = p.get_data_length();
    std::uint8_t* mem = locate(p.get_address(), len);
    if (mem == nullptr) {
        p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    Request r;
    r.port = port;
    r.arrival = pl_.edge_at_or_after(sc_core::sc_time_stamp() + delay);
    r.length = len;
    round_.push_back(&r);
    sc_core::wait(sc_core::SC_ZERO_TIME);
    if (!r.granted) arbitrate();
    const std::uint64_t start = r.start, end = r.start + r.occupancy;
    const std::uint64_t done = end + static_cast<std::uint64_t>(cfg_.latency_cycles);
    if (p.is_write()) {
        std::memcpy(mem, p.get_data_ptr(), len);
        bytes_written_ += len;
        writing_.set(static_cast<std::uint64_t>(port) + 1, pl_.at(start));
        writing_.set(0, pl_.at(end));
    } else {
        std::memcpy(p.get_data_ptr(), mem, len);
        bytes_read_ += len;
        reading_.set(static_cast<std::uint64_t>(port) + 1, pl_.at(start));
        reading_.set(0, pl_.at(end));
    }
    busy_cycles_ += r.occupancy;
    activity_.add(pl_.at(start), pl_.at(end));
    stats_.ddr_bytes(pl_.at(start), len);
    delay = pl_.at(done) - sc_core::sc_time_stamp();
    if (auto* timing = p.get_extension<AxiTiming>())
        timing->data_end = pl_.at(end) - sc_core::sc_time_stamp();
    p.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace binofeat::model
