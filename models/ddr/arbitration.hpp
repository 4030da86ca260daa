// The memory controller's arbitration, shared by the timing models: requests made in the same
// delta cycle form one round; the first requester to resume after a delta in which no request
// joined grants them all, by arrival cycle, then port number (the fixed priority: capture L,
// capture R, rectifier, DMA, processor), then AXI ID; every request of the round returns in the
// same delta. So the order in which SystemC happens to run the initiators' processes never
// decides who goes first (docs/ddr.md, "Controller order").
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <systemc>
#include <utility>
#include <vector>

namespace binofeat::model {

// `Request` has the fields port, id, arrival and granted (Ddr::Burst and what derives from it).
template <class Request>
class ArbitrationRound {
  public:
    // `grant` is called once per request, in the round's order.
    explicit ArbitrationRound(std::function<void(Request&)> grant) : grant_(std::move(grant)) {}

    // Joins the current round and returns (in an SC_THREAD) once the round has been granted.
    // A round closes once a delta cycle has passed in which no request joined it: requests that
    // other requests' completions cause within the same time step (a row read that frees a line,
    // a slot that frees an engine) still join, so the port priority, not the order in which the
    // kernel runs the processes, decides among them.
    void join(Request& r) {
        round_.push_back(&r);
        last_join_delta_ = sc_core::sc_delta_count();
        while (!r.granted) {
            sc_core::wait(sc_core::SC_ZERO_TIME);
            if (!r.granted && sc_core::sc_delta_count() > last_join_delta_ + 1) {
                grant_round();
                granted_delta_ = sc_core::sc_delta_count();
            }
        }
        // Every request of a round returns in the same delta, the one after the grant, whichever
        // process granted it: what the masters do next cannot depend on who ran first.
        if (granted_delta_ == sc_core::sc_delta_count()) sc_core::wait(sc_core::SC_ZERO_TIME);
    }

  private:
    void grant_round() {
        // A stable insertion sort: a round holds a few requests, and std::stable_sort would
        // allocate its buffer for each.
        const auto before = [](const Request* a, const Request* b) {
            if (a->arrival != b->arrival) return a->arrival < b->arrival;
            return a->port != b->port ? a->port < b->port : a->id < b->id;
        };
        for (std::size_t i = 1; i < round_.size(); ++i) {
            Request* r = round_[i];
            std::size_t j = i;
            for (; j > 0 && before(r, round_[j - 1]); --j) round_[j] = round_[j - 1];
            round_[j] = r;
        }
        for (Request* r : round_) {
            grant_(*r);
            r->granted = true;
        }
        round_.clear();
    }

    std::function<void(Request&)> grant_;
    std::vector<Request*> round_;  // requests of the current round
    std::uint64_t last_join_delta_ = 0, granted_delta_ = ~std::uint64_t{0};
};

}  // namespace binofeat::model
