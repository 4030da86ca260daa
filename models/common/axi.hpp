// Blocking memory-mapped accesses for initiators. Each helper returns the delay the target
// annotated; the caller waits for it (a timed model must never drop it).
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <systemc>
#include <tlm>

namespace binofeat::model {

// Filled in by the DDR controller: when a burst's data phase ends (the write data has been
// taken, or the read data delivered), as a delay from the call like the response's.
struct AxiTiming : tlm::tlm_extension<AxiTiming> {
    sc_core::sc_time data_end;
    tlm_extension_base* clone() const override { return new AxiTiming(*this); }
    void copy_from(const tlm_extension_base& other) override {
        *this = static_cast<const AxiTiming&>(other);
    }
};

// Delays from the moment a call returns: end of the data phase, and the response.
struct Phases {
    sc_core::sc_time data_end, response;
};

// One transaction (an AXI4 burst or an AXI-Lite access). A target that does not report its
// data phase is taken to end it with the response.
template <typename Socket>
Phases transact_phases(Socket& socket, tlm::tlm_command cmd, std::uint64_t address,
                       std::uint8_t* data, unsigned length) {
    tlm::tlm_generic_payload p;
    p.set_command(cmd);
    p.set_address(address);
    p.set_data_ptr(data);
    p.set_data_length(length);
    p.set_streaming_width(length);
    p.set_byte_enable_ptr(nullptr);
    p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    AxiTiming timing;
    timing.data_end = sc_core::sc_max_time();
    p.set_extension(&timing);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    socket->b_transport(p, delay);
    p.clear_extension(&timing);
    if (!p.is_response_ok()) {
        SC_REPORT_ERROR(socket.name(), ("bus error: " + p.get_response_string()).c_str());
    }
    return {timing.data_end == sc_core::sc_max_time() ? delay : timing.data_end, delay};
}

template <typename Socket>
sc_core::sc_time transact(Socket& socket, tlm::tlm_command cmd, std::uint64_t address,
                          std::uint8_t* data, unsigned length) {
    return transact_phases(socket, cmd, address, data, length).response;
}

// A buffer as bursts of at most `burst` bytes, issued back to back with at most `outstanding`
// in flight: when that many are waiting for their response, the next one is issued when the
// oldest returns (the caller's thread waits for that). Returns the delays, from the moment of
// return, to the end of the last data phase and to the last response.
template <typename Socket>
Phases burst_run(Socket& socket, tlm::tlm_command cmd, std::uint64_t base, std::uint8_t* data,
                 std::size_t length, unsigned burst, unsigned outstanding) {
    std::deque<sc_core::sc_time> in_flight;  // response times, oldest first
    sc_core::sc_time data_end = sc_core::sc_time_stamp(), last = sc_core::sc_time_stamp();
    for (std::size_t off = 0; off < length; off += burst) {
        if (in_flight.size() >= outstanding) {
            const sc_core::sc_time oldest = in_flight.front();
            in_flight.pop_front();
            if (oldest > sc_core::sc_time_stamp()) sc_core::wait(oldest - sc_core::sc_time_stamp());
        }
        const auto n = static_cast<unsigned>(std::min<std::size_t>(burst, length - off));
        const Phases ph = transact_phases(socket, cmd, base + off, data + off, n);
        in_flight.push_back(sc_core::sc_time_stamp() + ph.response);
        data_end = std::max(data_end, sc_core::sc_time_stamp() + ph.data_end);
        last = std::max(last, sc_core::sc_time_stamp() + ph.response);
    }
    return {data_end - sc_core::sc_time_stamp(), last - sc_core::sc_time_stamp()};
}

}  // namespace binofeat::model
