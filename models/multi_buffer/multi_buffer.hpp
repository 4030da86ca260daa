// The Multi Buffer: a ring of five sections of key-point records (descriptor + x + y of
// soc.coordinate_bits, 148 bits with the paper's 10; a slot holds the simulator's Feature
// whatever the width). Two are written (current left and right), three are read (RP previous
// left, RL current left, RR current right). Section state is explicit; records beyond a section's
// capacity are dropped and counted. Writes come over fe2mb, reads over mb2me.
//
// Both ports are memory mapped (base protocol): section s holds its records from
// s * section_bytes() (record i at i * kRecordBytes, `algo.max_records` of them), and the
// control words from control_base(): word s is section s's record count. The extractor writes
// each record to its slot and closes the section by writing to its control word the number of
// records it offered (those past the capacity were not written: the difference is the drop
// count). The match executor reads a section's control word, then its records. Anything else
// (a read on the write port, a write on the read port, a misaligned or partial record, a
// section not in the state the access needs, byte enables) is answered with an error status.
#pragma once

#include <tlm_utils/simple_target_socket.h>

#include <functional>
#include <systemc>
#include <tlm>
#include <vector>

#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "io/io.hpp"
#include "multi_buffer/multi_buffer_sections.hpp"

namespace binofeat::model {

constexpr int kSections = kMultiBufferSections;

class MultiBuffer : public sc_core::sc_module {
  public:
    enum class State { Free, Writing, Full, Reading };
    tlm_utils::simple_target_socket<MultiBuffer> fe2mb;  // write port
    tlm_utils::simple_target_socket<MultiBuffer> mb2me;  // read port
    static constexpr unsigned kRecordBytes = sizeof(Feature);

    MultiBuffer(sc_core::sc_module_name name, int section_records, bool binocular, Stats& stats,
                Tracer& tracer, std::function<void(ImageFeatures&&)> written);

    // The extractor's section-free handshake at start of image: blocks until a section is free.
    int acquire(int frame, int camera);
    struct FrameSections {
        int rl = -1, rr = -1, rp = -1;
    };
    // Blocks until frame k's images are complete; RP is frame k-1's left section (-1 for k = 0).
    FrameSections wait_frame(int k);
    // The same without blocking: false if frame k's images are not complete yet.
    bool try_frame(int k, FrameSections& out);
    // Whether frame k's images are complete (their sections Full, or already Reading), without
    // taking them: an observer's view (the RTL co-simulation's TLM reference, which must not act
    // on the sections).
    bool frame_complete(int k, FrameSections& out) const;
    // A section's records (an observer's view; the match executor reads them over mb2me).
    const std::vector<Feature>& records(int section) const { return sections_[section].records; }
    // Without blocking: a free section for the image, or -1.
    int try_acquire(int frame, int camera);
    // Notified whenever a section changes state.
    const sc_core::sc_event& changed_event() const { return changed_; }
    void release(int section);
    int section_records() const { return section_records_; }
    // A section's state (tests).
    State state(int section) const { return sections_[section].state; }
    std::uint64_t section_bytes() const {
        return static_cast<std::uint64_t>(section_records_) * kRecordBytes;
    }
    std::uint64_t control_base() const { return kSections * section_bytes(); }

  private:
    struct Section {
        State state = State::Free;
        int frame = -1, camera = -1;
        std::vector<Feature> records;
        std::size_t dropped = 0;
    };
    void write(tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    void read(tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    int find(int frame, int camera, State s) const;
    void set_state(int s, State st);

    int section_records_;  // records a section holds (algo.max_records)
    bool binocular_;
    Stats& stats_;
    std::function<void(ImageFeatures&&)> written_;
    Section sections_[kSections];
    int next_ = 0;  // ring pointer
    sc_core::sc_event changed_;
    Probe state_[kSections], count_[kSections];
    Stats::Level fill_[kSections];
};

// One access of either port (a record, records, or a section's control word); an error
// response is reported through SC_REPORT_ERROR.
template <typename Socket>
void access_multi_buffer(Socket& socket, tlm::tlm_command cmd, std::uint64_t address, void* data,
                         unsigned length) {
    tlm::tlm_generic_payload p;
    p.set_command(cmd);
    p.set_address(address);
    p.set_data_ptr(static_cast<unsigned char*>(data));
    p.set_data_length(length);
    p.set_streaming_width(length);
    p.set_byte_enable_ptr(nullptr);
    p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    sc_core::sc_time d = sc_core::SC_ZERO_TIME;
    socket->b_transport(p, d);
    if (!p.is_response_ok())
        SC_REPORT_ERROR(socket.name(),
                        ("multi-buffer access failed: " + p.get_response_string()).c_str());
}

// The extractor's side of the write port.
template <typename Socket>
void write_multi_buffer(Socket& socket, std::uint64_t address, const void* data, unsigned length) {
    access_multi_buffer(socket, tlm::TLM_WRITE_COMMAND, address, const_cast<void*>(data), length);
}

// A key point into the next slot of its section, unless the section is full; `offered` counts
// every record offered to the section. Returns whether it was stored.
template <typename Socket>
bool write_record(Socket& socket, const MultiBuffer& mb, int section, std::uint32_t& offered,
                  const Feature& f, int capacity) {
    const bool room = offered < static_cast<std::uint32_t>(capacity);
    if (room) {
        write_multi_buffer(socket,
                           static_cast<std::uint64_t>(section) * mb.section_bytes() +
                               offered * std::uint64_t{MultiBuffer::kRecordBytes},
                           &f, MultiBuffer::kRecordBytes);
    }
    ++offered;
    return room;
}

// Closes a section with the number of records offered to it.
template <typename Socket>
void close_section(Socket& socket, const MultiBuffer& mb, int section, std::uint32_t& offered) {
    write_multi_buffer(socket, mb.control_base() + 4 * static_cast<std::uint64_t>(section),
                       &offered, 4);
    offered = 0;
}

// The match executor's side of the read port: a section's count from its control word, then
// its records (an error response is reported through SC_REPORT_ERROR).
template <typename Socket>
std::vector<Feature> read_section(Socket& socket, const MultiBuffer& mb, int section) {
    auto read = [&](std::uint64_t address, void* data, unsigned length) {
        access_multi_buffer(socket, tlm::TLM_READ_COMMAND, address, data, length);
    };
    if (section < 0) return {};
    const auto s = static_cast<std::uint64_t>(section);
    std::uint32_t n = 0;
    read(mb.control_base() + 4 * s, &n, 4);
    std::vector<Feature> out(n);
    if (n > 0) read(s * mb.section_bytes(), out.data(), n * MultiBuffer::kRecordBytes);
    return out;
}

}  // namespace binofeat::model
