// The memory controller's arbitration, shared by the timing models: requests made in the same
// delta cycle form one round; the round closes at the start of the second delta after its last
// request joined (a delta passed in which no request joined it) and grants them all, by arrival
// cycle, then port number (the fixed priority: capture L, capture R, rectifier, DMA, processor),
// then AXI ID; every request of the round returns in the delta after the grant, in the order it
// joined. So the order in which SystemC happens to run the initiators' processes never decides
// who goes first (docs/ddr.md, "Controller order").
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <systemc>
#include <utility>
#include <vector>

namespace binofeat::model {

// `Request` has the fields port, id, arrival, granted and returned (an sc_event*; Ddr::Burst and
// what derives from it).
template <class Request>
class ArbitrationRound {
  public:
    // `grant` is called once per request, in the round's order. Constructed during elaboration
    // (it spawns the method that closes the rounds).
    explicit ArbitrationRound(std::function<void(Request&)> grant) : grant_(std::move(grant)) {
        spawn_method(
            wake_, [this] { close(); }, "arbitration");
        spawn_method(
            due_, [this] { admit(); }, "admission");
    }

    // Joins the current round and returns (in an SC_THREAD) once the round has been granted, in
    // the delta after the grant. A round closes once a delta cycle has passed in which no request
    // joined it: requests that other requests' completions cause within the same time step (a
    // row read that frees a line, a slot that frees an engine) still join, so the port priority,
    // not the order in which the kernel runs the processes, decides among them. A request made
    // in the closing delta itself opens the next round.
    void join(Request& r) {
        sc_core::sc_event& returned = take_event(r);
        enter(r);
        wait_for_grant(r, returned);
    }

    // As join(), at `start` (now or later: the first delta of that time step, where a process
    // woken then would join), without waking the calling process before: a write joins when
    // its port has taken its data.
    void join_at(Request& r, const sc_core::sc_time& start) {
        const sc_core::sc_time now = sc_core::sc_time_stamp();
        if (start <= now) return join(r);
        sc_core::sc_event& returned = take_event(r);
        pending_.push_back({start, &r});
        due_.notify(start - now);  // an earlier one already notified stays
        wait_for_grant(r, returned);
    }

  private:
    // A method process sensitive to `event`, not run at the start.
    template <class Body>
    static void spawn_method(sc_core::sc_event& event, Body body, const char* name) {
        sc_core::sc_spawn_options options;
        options.spawn_method();
        options.dont_initialize();
        options.set_sensitivity(&event);
        sc_core::sc_spawn(body, sc_core::sc_gen_unique_name(name), &options);
    }

    struct Pending {
        sc_core::sc_time start;
        Request* request;
    };

    sc_core::sc_event& take_event(Request& r) {
        if (free_.empty()) {
            events_.push_back(std::make_unique<sc_core::sc_event>());
            free_.push_back(events_.back().get());
        }
        sc_core::sc_event* e = free_.back();
        free_.pop_back();
        r.returned = e;
        return *e;
    }

    void enter(Request& r) {
        if (round_.empty()) wake_.notify(sc_core::SC_ZERO_TIME);
        round_.push_back(&r);
        last_join_delta_ = sc_core::sc_delta_count();
    }

    // The process waits, without polling, for its event: the closing method notifies it for
    // the delta after the grant.
    void wait_for_grant(Request& r, sc_core::sc_event& returned) {
        while (!r.granted) sc_core::wait(returned);
        free_.push_back(&returned);
    }

    // The admitting method: in the first delta of a time step some pending request starts at,
    // those requests join the round (in the order they were made), and the next one is due.
    void admit() {
        const sc_core::sc_time now = sc_core::sc_time_stamp();
        std::size_t kept = 0;
        for (const Pending& p : pending_) {
            if (p.start <= now) {
                enter(*p.request);
            } else {
                pending_[kept++] = p;
            }
        }
        pending_.resize(kept);
        if (pending_.empty()) return;
        sc_core::sc_time next = pending_.front().start;
        for (const Pending& p : pending_) next = std::min(next, p.start);
        due_.notify(next - now);
    }

    // The closing method: it runs in the delta after a round's first request and in every delta
    // after that until one passed without a join; then it grants the round.
    void close() {
        if (round_.empty()) return;
        if (sc_core::sc_delta_count() <= last_join_delta_ + 1) {
            sc_core::next_trigger(sc_core::SC_ZERO_TIME);
            return;
        }
        // The requests return in the order they joined: their events are notified the last
        // first, as the kernel triggers a delta's notifications in the reverse of their order.
        for (std::size_t i = round_.size(); i-- > 0;)
            round_[i]->returned->notify(sc_core::SC_ZERO_TIME);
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
    std::vector<Request*> round_;   // requests of the current round, in the order they joined
    std::vector<Pending> pending_;  // requests made for a later time step (join_at)
    // A waiting request's return: one event per request in flight, reused.
    std::vector<std::unique_ptr<sc_core::sc_event>> events_;
    std::vector<sc_core::sc_event*> free_;
    sc_core::sc_event wake_;  // a round has opened: the closing method runs in the next delta
    sc_core::sc_event due_;   // a pending request's time step has come
    std::uint64_t last_join_delta_ = 0;
};

}  // namespace binofeat::model
