// Blocking memory-mapped accesses for initiators. Each helper returns the delay the target
// annotated; the caller waits for it (a timed model must never drop it).
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <systemc>
#include <tlm>

namespace binofeat::model {

// One transaction (an AXI4 burst or an AXI-Lite access).
template <typename Socket>
sc_core::sc_time transact(Socket& socket, tlm::tlm_command cmd, std::uint64_t address,
                          std::uint8_t* data, unsigned length) {
    tlm::tlm_generic_payload p;
    p.set_command(cmd);
    p.set_address(address);
    p.set_data_ptr(data);
    p.set_data_length(length);
    p.set_streaming_width(length);
    p.set_byte_enable_ptr(nullptr);
    p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    socket->b_transport(p, delay);
    if (!p.is_response_ok()) {
        SC_REPORT_ERROR(socket.name(), ("bus error: " + p.get_response_string()).c_str());
    }
    return delay;
}

// A buffer as bursts of at most `burst` bytes, issued back to back with at most `outstanding`
// in flight: when that many are waiting for their response, the next one is issued when the
// oldest returns (the caller's thread waits for that). Returns the delay from the moment of
// return until the last response.
template <typename Socket>
sc_core::sc_time burst_run(Socket& socket, tlm::tlm_command cmd, std::uint64_t base,
                           std::uint8_t* data, std::size_t length, unsigned burst,
                           unsigned outstanding) {
    std::deque<sc_core::sc_time> in_flight;  // response times, oldest first
    sc_core::sc_time last = sc_core::sc_time_stamp();
    for (std::size_t off = 0; off < length; off += burst) {
        if (in_flight.size() >= outstanding) {
            const sc_core::sc_time oldest = in_flight.front();
            in_flight.pop_front();
            if (oldest > sc_core::sc_time_stamp()) sc_core::wait(oldest - sc_core::sc_time_stamp());
        }
        const auto n = static_cast<unsigned>(std::min<std::size_t>(burst, length - off));
        const sc_core::sc_time done =
            sc_core::sc_time_stamp() + transact(socket, cmd, base + off, data + off, n);
        in_flight.push_back(done);
        last = std::max(last, done);
    }
    return last - sc_core::sc_time_stamp();
}

}  // namespace binofeat::model
