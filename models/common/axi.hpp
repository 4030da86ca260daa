// Blocking memory-mapped accesses for initiators. Each helper returns the delay the target
// annotated; the caller waits for it (a timed model must never drop it).
#pragma once

#include <algorithm>
#include <cstdint>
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

// A buffer as bursts of at most `burst` bytes issued back to back (outstanding together); the
// delay until the last response.
template <typename Socket>
sc_core::sc_time burst_run(Socket& socket, tlm::tlm_command cmd, std::uint64_t base,
                           std::uint8_t* data, std::size_t length, unsigned burst) {
    sc_core::sc_time last = sc_core::SC_ZERO_TIME;
    for (std::size_t off = 0; off < length; off += burst) {
        const auto n = static_cast<unsigned>(std::min<std::size_t>(burst, length - off));
        last = std::max(last, transact(socket, cmd, base + off, data + off, n));
    }
    return last;
}

}  // namespace binofeat::model
