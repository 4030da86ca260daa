// Blocking memory-mapped accesses for initiators. Each helper returns the delay the target
// annotated; the caller waits for it (a timed model must never drop it).
#pragma once

#include <algorithm>
#include <cstdint>
#include <systemc>
#include <tlm>
#include <vector>

namespace binofeat::model {

// An AXI master's burst attributes, carried with each transaction as an ignorable extension:
// a base-protocol target may disregard it, the Zynq memory path checks it (AXI3: at most 16
// beats, INCR bursts, no burst across a 4 KB boundary).
struct AxiAttributes : tlm::tlm_extension<AxiAttributes> {
    enum class Burst { Fixed, Incr, Wrap };
    unsigned id = 0;          // AxID: the master
    unsigned beats = 1;       // AxLEN + 1
    unsigned beat_bytes = 8;  // 2^AxSIZE
    Burst burst = Burst::Incr;
    tlm_extension_base* clone() const override { return new AxiAttributes(*this); }
    void copy_from(const tlm_extension_base& other) override {
        *this = static_cast<const AxiAttributes&>(other);
    }
};

// Filled in by the memory path: when a burst's data phase ends (the write data has been
// taken, or the read data delivered), as a delay from the call like the response's.
struct AxiTiming : tlm::tlm_extension<AxiTiming> {
    sc_core::sc_time data_end;
    tlm_extension_base* clone() const override { return new AxiTiming(*this); }
    void copy_from(const tlm_extension_base& other) override {
        *this = static_cast<const AxiTiming&>(other);
    }
};

// The response times of the bursts a master has in flight, shared by all its engines (the
// rectifier's row reader and LUT engine are one master).
struct AxiInFlight {
    std::vector<sc_core::sc_time> responses;
    std::vector<unsigned> waiting;  // engines waiting for a free slot
};

// What an AXI master may issue: its ID, data width, longest burst and bursts in flight.
struct AxiMaster {
    unsigned id = 0;
    unsigned beat_bytes = 8;
    unsigned max_beats = 16;
    unsigned outstanding = 8;
    AxiInFlight* in_flight = nullptr;  // shared by the master's engines; null: this run's own
    unsigned engine = 0;  // which of the master's engines (AxID = id * 16 + engine); the lower
                          // engine goes first when several want a slot or the memory at once
    unsigned max_burst_bytes() const { return beat_bytes * max_beats; }
};

// The shape of the port a master sits on: what every master on it may issue.
struct AxiPort {
    unsigned beat_bytes = 8;
    unsigned max_beats = 16;
    unsigned outstanding = 8;
    unsigned max_burst_bytes() const { return beat_bytes * max_beats; }
    AxiMaster master(unsigned id, AxiInFlight* shared = nullptr) const {
        return {id, beat_bytes, max_beats, outstanding, shared};
    }
};

constexpr std::uint64_t kAxiBoundary = 4096;  // no AXI burst crosses a 4 KB boundary

// Delays from the moment a call returns: end of the data phase, and the response.
struct Phases {
    sc_core::sc_time data_end, response;
};

// One transaction (an AXI burst or an AXI-Lite access). A target that does not report its data
// phase is taken to end it with the response. A failed response is reported as an error.
// Payloads for transact_phases, reused: constructing one allocates its extension array, which
// a model making ten thousand bursts a frame would otherwise do for each. Every field a
// transaction uses is set anew; the processes of one kernel share the pool (one OS thread).
class PayloadPool {
  public:
    class Lease {
      public:
        explicit Lease(PayloadPool& pool) : pool_(pool), p_(pool.take()) {}
        ~Lease() { pool_.free_.push_back(p_); }
        Lease(const Lease&) = delete;
        Lease& operator=(const Lease&) = delete;
        tlm::tlm_generic_payload& operator*() const { return *p_; }

      private:
        PayloadPool& pool_;
        tlm::tlm_generic_payload* p_;
    };
    static PayloadPool& instance() {
        static PayloadPool pool;
        return pool;
    }
    ~PayloadPool() {
        for (auto* p : free_) delete p;
    }

  private:
    tlm::tlm_generic_payload* take() {
        if (free_.empty()) return new tlm::tlm_generic_payload;
        tlm::tlm_generic_payload* p = free_.back();
        free_.pop_back();
        return p;
    }
    std::vector<tlm::tlm_generic_payload*> free_;
};

template <typename Socket>
Phases transact_phases(Socket& socket, tlm::tlm_command cmd, std::uint64_t address,
                       std::uint8_t* data, unsigned length, const AxiMaster* master = nullptr) {
    const PayloadPool::Lease lease(PayloadPool::instance());
    tlm::tlm_generic_payload& p = *lease;
    p.set_gp_option(tlm::TLM_MIN_PAYLOAD);
    p.set_dmi_allowed(false);
    p.set_byte_enable_length(0);
    p.set_command(cmd);
    p.set_address(address);
    p.set_data_ptr(data);
    p.set_data_length(length);
    p.set_streaming_width(length);
    p.set_byte_enable_ptr(nullptr);
    p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    // "Not reported": the kernel's largest time (fetched once; it never changes).
    static const sc_core::sc_time not_reported = sc_core::sc_max_time();
    AxiTiming timing;
    timing.data_end = not_reported;
    p.set_extension(&timing);
    AxiAttributes attributes;
    if (master != nullptr) {
        attributes.id = master->id * 16 + master->engine;
        attributes.beat_bytes = master->beat_bytes;
        // An unaligned start takes a partial first beat.
        attributes.beats = static_cast<unsigned>(
            (address % master->beat_bytes + length + master->beat_bytes - 1) / master->beat_bytes);
        p.set_extension(&attributes);
    }
    // The extensions live on this stack: a pooled payload must not keep them, also when
    // b_transport throws.
    struct Clear {
        tlm::tlm_generic_payload& p;
        AxiTiming* timing;
        AxiAttributes* attributes;
        ~Clear() {
            p.clear_extension(timing);
            if (attributes != nullptr) p.clear_extension(attributes);
        }
    } clear{p, &timing, master != nullptr ? &attributes : nullptr};
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    socket->b_transport(p, delay);
    if (!p.is_response_ok()) {
        SC_REPORT_ERROR(socket.name(), ("bus error: " + p.get_response_string()).c_str());
    }
    return {timing.data_end == not_reported ? delay : timing.data_end, delay};
}

template <typename Socket>
sc_core::sc_time transact(Socket& socket, tlm::tlm_command cmd, std::uint64_t address,
                          std::uint8_t* data, unsigned length) {
    return transact_phases(socket, cmd, address, data, length).response;
}

// A buffer as AXI bursts of at most the master's burst length (an unaligned start counts its
// partial first beat), split at 4 KB boundaries, issued
// back to back while fewer than `outstanding` of the master's bursts wait for their response;
// otherwise the next one is issued when the earliest returns (the caller's thread waits for
// that). Returns the delays, from the moment of return, to the end of the last data phase and
// to the last response.
template <typename Socket>
Phases burst_run(Socket& socket, const AxiMaster& master, tlm::tlm_command cmd, std::uint64_t base,
                 std::uint8_t* data, std::size_t length) {
    AxiInFlight own;
    std::vector<sc_core::sc_time>& in_flight =
        master.in_flight ? master.in_flight->responses : own.responses;
    sc_core::sc_time data_end = sc_core::sc_time_stamp(), last = data_end;
    for (std::size_t off = 0; off < length;) {
        // A slot: the oldest response frees one. Engines that want a slot at the same time
        // take them in engine order (a higher one yields for a delta while a lower one waits).
        bool registered = false, yielded = false;
        while (true) {
            const sc_core::sc_time now = sc_core::sc_time_stamp();
            in_flight.erase(std::remove_if(in_flight.begin(), in_flight.end(),
                                           [&](const sc_core::sc_time& t) { return t <= now; }),
                            in_flight.end());
            std::vector<unsigned>* waiting =
                master.in_flight ? &master.in_flight->waiting : nullptr;
            const bool lower_waits =
                waiting != nullptr && std::any_of(waiting->begin(), waiting->end(),
                                                  [&](unsigned e) { return e < master.engine; });
            // A lower engine waiting now gets one delta to take the slot; one asleep until a
            // later response does not hold it up longer.
            if (in_flight.size() < master.outstanding && (!lower_waits || yielded)) break;
            if (waiting != nullptr && !registered) {
                waiting->push_back(master.engine);
                registered = true;
            }
            if (in_flight.size() < master.outstanding) {
                sc_core::wait(sc_core::SC_ZERO_TIME);
                yielded = true;
            } else {
                sc_core::wait(*std::min_element(in_flight.begin(), in_flight.end()) - now);
                yielded = false;
            }
        }
        if (registered) {
            auto& w = master.in_flight->waiting;
            w.erase(std::find(w.begin(), w.end(), master.engine));
        }
        const std::uint64_t at = base + off;
        const std::uint64_t to_boundary = kAxiBoundary - at % kAxiBoundary;
        const auto n = static_cast<unsigned>(
            std::min<std::uint64_t>({master.max_burst_bytes(), length - off, to_boundary}));
        const Phases ph = transact_phases(socket, cmd, at, data + off, n, &master);
        const sc_core::sc_time now = sc_core::sc_time_stamp();
        in_flight.push_back(now + ph.response);
        data_end = std::max(data_end, now + ph.data_end);
        last = std::max(last, now + ph.response);
        off += n;
    }
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    return {data_end - now, last - now};
}

}  // namespace binofeat::model
