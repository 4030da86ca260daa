// The DDR frame buffers: `frame_buffers.banks` banks per camera (two: the ping-pong buffer) as
// explicit bank state plus an event. A camera frame gets a bank in every camera or in none, so
// left and right stay paired. A bank is written by capture, then read by the rectifier, then
// free again. A frame that finds no free bank is dropped (policy drop_newest) or takes the
// banks of the oldest frame still waiting to be read (overwrite_oldest); in trigger mode the
// capture only starts a frame for which it has reserved a bank in every camera.
#pragma once

#include <deque>
#include <systemc>
#include <vector>

#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "frame_buffers_config.hpp"

namespace binofeat::model {

class FrameBuffers : public sc_core::sc_module {
  public:
    enum class State { Free, Writing, Ready, Reading };
    struct Pair {
        int camera_frame = 0;
        int bank[2] = {-1, -1};
        sc_core::sc_time first_pixel;
        sc_core::sc_time capture_start[2], capture_end[2];
    };

    FrameBuffers(sc_core::sc_module_name name, const FrameBuffersConfig& cfg, int cameras,
                 Stats& stats, Tracer& tracer);

    // Trigger mode: blocks until every camera has a bank no frame has claimed, and claims one
    // for the next frame to start.
    void reserve();
    // At a camera's start of frame: its bank for this frame, or -1 if the frame is dropped.
    int acquire(int camera, int camera_frame, const sc_core::sc_time& first_pixel);
    // Capture finished writing (ok) or lost data (overflow): the bank is Ready or Free.
    void complete(int camera, int camera_frame, int bank, bool ok, const sc_core::sc_time& start,
                  const sc_core::sc_time& end);
    // Blocks until the oldest captured frame is Ready in every camera; marks its banks Reading.
    // The pairs are the processed frames 0, 1, ... in the order they are handed out: each is
    // recorded then (its camera frame and first pixel, and the captures' stages).
    Pair wait_pair();
    void release(int camera, int bank);
    // Frames that got banks, and frames that left without being processed (lost or overwritten).
    int admitted() const { return admitted_; }
    int discarded() const { return discarded_; }
    // A bank's state (tests).
    State state(int camera, int bank) const {
        return state_[camera][static_cast<std::size_t>(bank)];
    }

  private:
    struct Pending {
        Pair pair;
        int done = 0;
        bool ok = true;
    };
    void set_state(int camera, int bank, State s);
    int free_banks(int camera) const;

    int cameras_, banks_;
    bool overwrite_;
    Stats& stats_;
    std::vector<State> state_[2];
    std::deque<Pending> queue_;  // admitted frames not yet handed to the rectifier, oldest first
    int reserved_ = 0;
    int decided_frame_ = -1;
    int decided_bank_[2] = {-1, -1};
    int admitted_ = 0, discarded_ = 0;
    int processed_ = 0;  // pairs handed out by wait_pair()
    sc_core::sc_event changed_;
    std::vector<Probe> probe_[2];
};

}  // namespace binofeat::model
