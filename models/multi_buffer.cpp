#include "multi_buffer.hpp"

#include <cstring>

namespace binofeat::model {

MultiBuffer::MultiBuffer(sc_core::sc_module_name name, const SocConfig& cfg, Stats& stats,
                         Tracer& tracer, std::vector<ImageFeatures>& written)
    : sc_module(name), fe2mb("fe2mb"), mb2me("mb2me"), cfg_(cfg), stats_(stats), written_(written) {
    fe2mb.register_b_transport(this, &MultiBuffer::write);
    mb2me.register_b_transport(this, &MultiBuffer::read);
    for (int s = 0; s < kSections; ++s) {
        state_[s] = tracer.probe(basename(), "section" + std::to_string(s) + "_state", 2);
        count_[s] = tracer.probe(basename(), "section" + std::to_string(s) + "_records", 11);
    }
}

void MultiBuffer::set_state(int s, State st) {
    sections_[s].state = st;
    state_[s].set(static_cast<std::uint64_t>(st));
    changed_.notify(sc_core::SC_ZERO_TIME);
}

int MultiBuffer::acquire(int frame, int camera) {
    while (true) {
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
        sc_core::wait(changed_);
    }
}

void MultiBuffer::write(tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    (void)delay;
    const int s = static_cast<int>(p.get_address());
    Section& sec = sections_[s];
    p.set_response_status(tlm::TLM_OK_RESPONSE);
    if (p.get_data_length() == 0) {  // end of image
        written_.push_back({sec.frame, sec.camera ? 'R' : 'L', sec.records, sec.dropped});
        stats_.frame_value(sec.frame, sec.camera ? "features_R" : "features_L", sec.records.size());
        stats_.frame_value(sec.frame, sec.camera ? "dropped_R" : "dropped_L", sec.dropped);
        set_state(s, State::Full);
        return;
    }
    if (sec.records.size() >= static_cast<std::size_t>(cfg_.algo.max_records)) {
        ++sec.dropped;
        stats_.count("records_dropped");
        return;
    }
    Feature f;
    std::memcpy(static_cast<void*>(&f), p.get_data_ptr(), sizeof f);
    sec.records.push_back(f);
    count_[s].set(sec.records.size());
    stats_.level(std::string(basename()) + ".section" + std::to_string(s),
                 static_cast<std::uint64_t>(cfg_.algo.max_records), sec.records.size(),
                 sc_core::sc_time_stamp());
}

void MultiBuffer::read(tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    (void)delay;
    const Section& sec = sections_[p.get_address()];
    const std::size_t bytes = sec.records.size() * sizeof(Feature);
    if (p.get_data_length() < bytes) {
        p.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
        return;
    }
    std::memcpy(p.get_data_ptr(), static_cast<const void*>(sec.records.data()), bytes);
    p.set_response_status(tlm::TLM_OK_RESPONSE);
}

int MultiBuffer::find(int frame, int camera, State s) const {
    for (int i = 0; i < kSections; ++i) {
        const Section& sec = sections_[i];
        if (sec.frame == frame && sec.camera == camera && sec.state == s) return i;
    }
    return -1;
}

MultiBuffer::FrameSections MultiBuffer::wait_frame(int k) {
    FrameSections f;
    while (true) {
        f.rl = find(k, 0, State::Full);
        f.rr = cfg_.binocular() ? find(k, 1, State::Full) : -1;
        if (f.rl >= 0 && (f.rr >= 0 || !cfg_.binocular())) break;
        sc_core::wait(changed_);
    }
    set_state(f.rl, State::Reading);
    if (f.rr >= 0) set_state(f.rr, State::Reading);
    f.rp = k > 0 ? find(k - 1, 0, State::Reading) : -1;
    return f;
}

void MultiBuffer::release(int s) {
    count_[s].set(0);
    stats_.level(std::string(basename()) + ".section" + std::to_string(s),
                 static_cast<std::uint64_t>(cfg_.algo.max_records), 0, sc_core::sc_time_stamp());
    set_state(s, State::Free);
}

}  // namespace binofeat::model
