#include "multi_buffer/multi_buffer.hpp"

#include <algorithm>
#include <cstring>

namespace binofeat::model {

MultiBuffer::MultiBuffer(sc_core::sc_module_name name, int section_records, bool binocular,
                         Stats& stats, Tracer& tracer, std::function<void(ImageFeatures&&)> written)
    : sc_module(name),
      fe2mb("fe2mb"),
      mb2me("mb2me"),
      section_records_(section_records),
      binocular_(binocular),
      stats_(stats),
      written_(std::move(written)) {
    fe2mb.register_b_transport(this, &MultiBuffer::write);
    mb2me.register_b_transport(this, &MultiBuffer::read);
    for (int s = 0; s < kSections; ++s) {
        state_[s] = tracer.probe(basename(), "section" + std::to_string(s) + "_state", 2);
        count_[s] = tracer.probe(basename(), "section" + std::to_string(s) + "_records", 11);
        fill_[s] = Stats::Level(stats, std::string(basename()) + ".section" + std::to_string(s));
    }
}

void MultiBuffer::set_state(int s, State st) {
    sections_[s].state = st;
    state_[s].set(static_cast<std::uint64_t>(st));
    changed_.notify(sc_core::SC_ZERO_TIME);
}

int MultiBuffer::try_acquire(int frame, int camera) {
    for (int i = 0; i < kSections; ++i) {
        const int s = (next_ + i) % kSections;
        if (sections_[s].state != State::Free) continue;
        next_ = (s + 1) % kSections;
        Section& sec = sections_[s];
        sec.frame = frame;
        sec.camera = camera;
        sec.records.clear();
        sec.dropped = 0;
        count_[s].set(0);
        set_state(s, State::Writing);
        return s;
    }
    return -1;
}

int MultiBuffer::acquire(int frame, int camera) {
    while (true) {
        const int s = try_acquire(frame, camera);
        if (s >= 0) return s;
        sc_core::wait(changed_);
    }
}

namespace {
bool plain(const tlm::tlm_generic_payload& p) {
    return p.get_byte_enable_ptr() == nullptr && p.get_streaming_width() == p.get_data_length();
}
}  // namespace

void MultiBuffer::write(tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    (void)delay;  // the write port takes a record per cycle: the extractor's own clocking
    p.set_response_status(tlm::TLM_OK_RESPONSE);
    const std::uint64_t a = p.get_address();
    if (!p.is_write()) {
        p.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
        return;
    }
    if (!plain(p)) {
        p.set_response_status(p.get_byte_enable_ptr() ? tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE
                                                      : tlm::TLM_BURST_ERROR_RESPONSE);
        return;
    }
    if (a >= control_base()) {  // close a section: the data is the number of records offered
        const std::uint64_t s = (a - control_base()) / 4;
        if ((a - control_base()) % 4 != 0 || s >= kSections || p.get_data_length() != 4 ||
            sections_[s].state != State::Writing) {
            p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
            return;
        }
        std::uint32_t offered = 0;
        std::memcpy(&offered, p.get_data_ptr(), 4);
        Section& sec = sections_[s];
        sec.dropped = offered - std::min<std::size_t>(offered, sec.records.size());
        if (sec.dropped > 0) stats_.count("records_dropped", sec.dropped);
        written_({sec.frame, sec.camera ? 'R' : 'L', sec.records, sec.dropped});
        stats_.frame_value(sec.frame, sec.camera ? "features_R" : "features_L", sec.records.size());
        stats_.frame_value(sec.frame, sec.camera ? "dropped_R" : "dropped_L", sec.dropped);
        set_state(static_cast<int>(s), State::Full);
        return;
    }
    const std::uint64_t s = a / section_bytes(), offset = a % section_bytes();
    Section& sec = sections_[s];
    // Records are written in order, each to the next slot of a section being written.
    if (p.get_data_length() != kRecordBytes || offset != sec.records.size() * kRecordBytes ||
        sec.state != State::Writing) {
        p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    Feature f;
    std::memcpy(static_cast<void*>(&f), p.get_data_ptr(), sizeof f);
    sec.records.push_back(f);
    count_[s].set(sec.records.size());
    fill_[s].set(static_cast<std::uint64_t>(section_records_), sec.records.size(),
                 sc_core::sc_time_stamp());
}

void MultiBuffer::read(tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    (void)delay;  // one record per cycle: the match executor's LOAD and RUNNING states count it
    const std::uint64_t a = p.get_address();
    if (!p.is_read()) {
        p.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
        return;
    }
    if (!plain(p)) {
        p.set_response_status(p.get_byte_enable_ptr() ? tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE
                                                      : tlm::TLM_BURST_ERROR_RESPONSE);
        return;
    }
    if (a >= control_base()) {
        const std::uint64_t s = (a - control_base()) / 4;
        if ((a - control_base()) % 4 != 0 || s >= kSections || p.get_data_length() != 4) {
            p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
            return;
        }
        const auto n = static_cast<std::uint32_t>(sections_[s].records.size());
        std::memcpy(p.get_data_ptr(), &n, 4);
        p.set_response_status(tlm::TLM_OK_RESPONSE);
        return;
    }
    const std::uint64_t s = a / section_bytes(), offset = a % section_bytes();
    const Section& sec = sections_[s];
    const std::uint64_t stored = sec.records.size() * kRecordBytes;
    if (sec.state != State::Reading || offset % kRecordBytes != 0 ||
        offset + p.get_data_length() > stored || p.get_data_length() % kRecordBytes != 0) {
        p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    std::memcpy(p.get_data_ptr(),
                reinterpret_cast<const std::uint8_t*>(sec.records.data()) + offset,
                p.get_data_length());
    p.set_response_status(tlm::TLM_OK_RESPONSE);
}

int MultiBuffer::find(int frame, int camera, State s) const {
    for (int i = 0; i < kSections; ++i) {
        const Section& sec = sections_[i];
        if (sec.frame == frame && sec.camera == camera && sec.state == s) return i;
    }
    return -1;
}

bool MultiBuffer::try_frame(int k, FrameSections& f) {
    f.rl = find(k, 0, State::Full);
    f.rr = binocular_ ? find(k, 1, State::Full) : -1;
    if (f.rl < 0 || (f.rr < 0 && binocular_)) return false;
    set_state(f.rl, State::Reading);
    if (f.rr >= 0) set_state(f.rr, State::Reading);
    f.rp = k > 0 ? find(k - 1, 0, State::Reading) : -1;
    return true;
}

bool MultiBuffer::frame_complete(int k, FrameSections& f) const {
    auto complete = [&](int camera) {
        const int s = find(k, camera, State::Full);
        return s >= 0 ? s : find(k, camera, State::Reading);
    };
    f.rl = complete(0);
    f.rr = binocular_ ? complete(1) : -1;
    f.rp = -1;
    if (k > 0) {  // frame k-1's left, Reading once its frame was taken
        f.rp = find(k - 1, 0, State::Reading);
        if (f.rp < 0) f.rp = find(k - 1, 0, State::Full);
    }
    return f.rl >= 0 && (f.rr >= 0 || !binocular_);
}

MultiBuffer::FrameSections MultiBuffer::wait_frame(int k) {
    FrameSections f;
    while (!try_frame(k, f)) sc_core::wait(changed_);
    return f;
}

void MultiBuffer::release(int s) {
    count_[s].set(0);
    fill_[s].set(static_cast<std::uint64_t>(section_records_), 0, sc_core::sc_time_stamp());
    set_state(s, State::Free);
}

}  // namespace binofeat::model
