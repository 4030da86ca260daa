// The memory controller's arbitration, shared by the timing models: requests made in the same
// delta cycle form one round; the round closes at the start of the second delta after its last
// request joined (a delta passed in which no request joined it) and grants them all, by arrival
// cycle, then port number (the fixed priority: capture L, capture R, rectifier, DMA, processor),
// then AXI ID; every request of the round returns in the delta after the grant, in the order it
// joined. So the order in which SystemC happens to run the initiators' processes never decides
// who goes first (docs/ddr.md, "Controller order").
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <systemc>
#include <utility>
#include <vector>

namespace binofeat::model {

// `Request` has the fields port, id, arrival and granted (Ddr::Burst and what derives from it).
template <class Request>
class ArbitrationRound {
  public:
    // `grant` is called once per request, in the round's order. Constructed during elaboration
    // (it spawns the method that closes the rounds).
    explicit ArbitrationRound(std::function<void(Request&)> grant) : grant_(std::move(grant)) {
        sc_core::sc_spawn_options options;
        options.spawn_method();
        options.dont_initialize();
        options.set_sensitivity(&wake_);
        sc_core::sc_spawn([this] { close(); }, sc_core::sc_gen_unique_name("arbitration"),
                          &options);
    }

    // Joins the current round and returns (in an SC_THREAD) once the round has been granted, in
    // the delta after the grant. A round closes once a delta cycle has passed in which no request
    // joined it: requests that other requests' completions cause within the same time step (a
    // row read that frees a line, a slot that frees an engine) still join, so the port priority,
    // not the order in which the kernel runs the processes, decides among them. A request made
    // in the closing delta itself opens the next round.
    void join(Request& r) {
        if (round_.empty()) wake_.notify(sc_core::SC_ZERO_TIME);
        const std::size_t slot = round_.size();
        if (slot == returned_.size()) returned_.push_back(std::make_unique<sc_core::sc_event>());
        round_.push_back(&r);
        last_join_delta_ = sc_core::sc_delta_count();
        // The process waits, without polling, for its slot's event: the closing method notifies
        // it for the delta after the grant.
        while (!r.granted) sc_core::wait(*returned_[slot]);
    }

  private:
    // The closing method: it runs in the delta after a round's first request and in every delta
    // after that until one passed without a join; then it grants the round.
    void close() {
        if (round_.empty()) return;
        if (sc_core::sc_delta_count() <= last_join_delta_ + 1) {
            sc_core::next_trigger(sc_core::SC_ZERO_TIME);
            return;
        }
        // The requests return in the order they joined: the slots' events are notified in it.
        for (std::size_t slot = round_.size(); slot-- > 0;)
            returned_[slot]->notify(sc_core::SC_ZERO_TIME);
        grant_round();
    }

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
    std::vector<Request*> round_;  // requests of the current round, in the order they joined
    // One event per place in a round: a waiting request's return (kept for the next rounds).
    std::vector<std::unique_ptr<sc_core::sc_event>> returned_;
    sc_core::sc_event wake_;  // a round has opened: the closing method runs in the next delta
    std::uint64_t last_join_delta_ = 0;
};

}  // namespace binofeat::model
