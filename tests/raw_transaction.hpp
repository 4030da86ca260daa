// One transaction as an arbitrary base-protocol initiator builds it, for the tests of a target's
// responses: any command, streaming width and byte enables, the AXI attributes only if given.
// Waits (in an SC_THREAD) for the delay the target annotated and returns the response status.
#pragma once

#include <cstdint>
#include <systemc>
#include <tlm>

#include "common/axi.hpp"

namespace binofeat::test {

struct RawOptions {
    model::AxiAttributes* attributes = nullptr;
    unsigned char* byte_enables = nullptr;
    unsigned byte_enable_length = 0;
    unsigned streaming_width = 0;  // 0: the length
};

template <typename Socket>
tlm::tlm_response_status raw_transaction(Socket& socket, tlm::tlm_command cmd,
                                         std::uint64_t address, std::uint8_t* data, unsigned length,
                                         const RawOptions& o = {}) {
    tlm::tlm_generic_payload p;
    p.set_command(cmd);
    p.set_address(address);
    p.set_data_ptr(data);
    p.set_data_length(length);
    p.set_streaming_width(o.streaming_width ? o.streaming_width : length);
    p.set_byte_enable_ptr(o.byte_enables);
    p.set_byte_enable_length(o.byte_enable_length);
    p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    if (o.attributes) p.set_extension(o.attributes);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    socket->b_transport(p, delay);
    if (o.attributes) p.clear_extension(o.attributes);
    sc_core::wait(delay);
    return p.get_response_status();
}

}  // namespace binofeat::test
