#include "frame_buffers/frame_buffers.hpp"

#include <algorithm>
#include <string>

namespace binofeat::model {

FrameBuffers::FrameBuffers(sc_core::sc_module_name name, const FrameBuffersConfig& cfg, int cameras,
                           Stats& stats, Tracer& tracer)
    : sc_module(name),
      cameras_(cameras),
      banks_(cfg.banks),
      overwrite_(cfg.policy == "overwrite_oldest"),
      stats_(stats) {
    for (int c = 0; c < cameras_; ++c) {
        state_[c].assign(static_cast<std::size_t>(banks_), State::Free);
        for (int b = 0; b < banks_; ++b) {
            probe_[c].push_back(tracer.probe(
                basename(), std::string(c ? "R" : "L") + "_bank" + std::to_string(b), 2));
        }
    }
}

void FrameBuffers::set_state(int c, int b, State s) {
    state_[c][static_cast<std::size_t>(b)] = s;
    probe_[c][static_cast<std::size_t>(b)].set(static_cast<std::uint64_t>(s));
    changed_.notify(sc_core::SC_ZERO_TIME);
}

int FrameBuffers::free_banks(int c) const {
    return static_cast<int>(std::count(state_[c].begin(), state_[c].end(), State::Free));
}

void FrameBuffers::reserve() {
    while (true) {
        int free = banks_;
        for (int c = 0; c < cameras_; ++c) free = std::min(free, free_banks(c));
        if (free > reserved_) break;
        sc_core::wait(changed_);
    }
    ++reserved_;
}

int FrameBuffers::acquire(int camera, int camera_frame, const sc_core::sc_time& first_pixel) {
    if (camera_frame == decided_frame_) return decided_bank_[camera];
    decided_frame_ = camera_frame;
    stats_.count("camera_frames");
    bool all = true;
    for (int c = 0; c < cameras_; ++c) {
        const auto it = std::find(state_[c].begin(), state_[c].end(), State::Free);
        decided_bank_[c] = it == state_[c].end() ? -1 : static_cast<int>(it - state_[c].begin());
        all = all && decided_bank_[c] >= 0;
    }
    if (!all && overwrite_) {
        // The oldest frame that is completely captured and not yet being read gives way.
        for (auto it = queue_.begin(); it != queue_.end(); ++it) {
            if (it->done < cameras_ || !it->ok) continue;
            for (int c = 0; c < cameras_; ++c) decided_bank_[c] = it->pair.bank[c];
            queue_.erase(it);
            stats_.count("frames_overwritten");
            ++discarded_;
            all = true;
            break;
        }
    }
    if (!all) {
        for (int c = 0; c < cameras_; ++c) decided_bank_[c] = -1;
        stats_.count("frames_dropped_no_bank");
        return -1;
    }
    if (reserved_ > 0) --reserved_;
    Pending p;
    p.pair.camera_frame = camera_frame;
    p.pair.first_pixel = first_pixel;
    for (int c = 0; c < cameras_; ++c) {
        p.pair.bank[c] = decided_bank_[c];
        set_state(c, decided_bank_[c], State::Writing);
    }
    queue_.push_back(p);
    ++admitted_;
    return decided_bank_[camera];
}

void FrameBuffers::complete(int camera, int camera_frame, int bank, bool ok,
                            const sc_core::sc_time& start, const sc_core::sc_time& end) {
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
        Pending& p = *it;
        if (p.pair.camera_frame != camera_frame) continue;
        ++p.done;
        p.ok = p.ok && ok;
        p.pair.capture_start[camera] = start;
        p.pair.capture_end[camera] = end;
        set_state(camera, bank, State::Ready);
        if (p.done == cameras_ && !p.ok) {
            // A pair that lost data is freed as soon as every camera has reported.
            for (int c = 0; c < cameras_; ++c) set_state(c, p.pair.bank[c], State::Free);
            stats_.count("frames_dropped_overflow");
            stats_.frame_lost();
            ++discarded_;
            queue_.erase(it);
        }
        return;
    }
}

FrameBuffers::Pair FrameBuffers::wait_pair() {
    while (queue_.empty() || queue_.front().done < cameras_ || !queue_.front().ok)
        sc_core::wait(changed_);
    const Pair pair = queue_.front().pair;
    queue_.pop_front();
    for (int c = 0; c < cameras_; ++c) set_state(c, pair.bank[c], State::Reading);
    // The pair becomes processed frame `processed_`: where it came from, and its captures.
    stats_.frame_source(processed_, pair.camera_frame, pair.first_pixel);
    for (int c = 0; c < cameras_; ++c) {
        stats_.stage(c ? "capture_R" : "capture_L", processed_, pair.capture_start[c],
                     pair.capture_end[c]);
    }
    ++processed_;
    return pair;
}

void FrameBuffers::release(int camera, int bank) {
    set_state(camera, bank, State::Free);
}

}  // namespace binofeat::model
