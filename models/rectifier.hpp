// Image rectification: a read engine fills a line buffer with source rows from the ping-pong
// bank (AXI4 bursts); an output engine emits each rectified row, 1 pixel per clock, as soon as
// the source rows its LUT entries need are in the buffer. The bank is freed once its last row
// has been read. Only the rows the map reads are fetched. Left then right image of each frame.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <deque>
#include <memory>
#include <systemc>
#include <tlm>

#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "config.hpp"
#include "ddr.hpp"
#include "frame_buffers.hpp"
#include "rectify.hpp"

namespace binofeat::model {

class Rectifier : public sc_core::sc_module {
  public:
    tlm_utils::simple_initiator_socket<Rectifier> rect2ddr;
    tlm_utils::simple_initiator_socket<Rectifier> rect2fe;

    Rectifier(sc_core::sc_module_name name, const SocConfig& cfg, const Clock& pl,
              const AddressMap& map, FrameBuffers& buffers, const RectifyMap* maps[2], Stats& stats,
              Tracer& tracer);

  private:
    struct Job {
        int frame, camera, bank;
        int loaded = 0;   // source rows below this have been read
        int evicted = 0;  // source rows below this have left the buffer
        ImageU8 source;   // the rows read so far (the line buffer's contents)
    };
    void reader();
    void writer();
    void evict(Job& job, int below);

    const SocConfig& cfg_;
    const Clock& pl_;
    AddressMap map_;
    FrameBuffers& buffers_;
    const RectifyMap* maps_[2];
    bool identity_[2] = {true, true};  // an identity map is a plain copy
    std::vector<int> need_[2];         // last source row each output row needs (-1: none)
    std::vector<int> keep_from_[2];    // smallest source row output rows >= y still need
    int first_row_[2] = {0, 0}, last_row_[2] = {-1, -1};  // the source rows the map reads at all
    Stats& stats_;
    std::deque<std::shared_ptr<Job>> jobs_;
    int used_ = 0;  // rows in the line buffer
    sc_core::sc_event changed_;
    Activity& activity_;       // emitting pixels
    Activity& read_activity_;  // fetching rows
    Probe used_probe_, line_, frame_;
};

}  // namespace binofeat::model
