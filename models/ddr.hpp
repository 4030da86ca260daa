// The AXI interconnect and DDR controller, with the camera frame buffers. Every initiator
// (capture x2, rectifier, DMA, ARM) binds to one multi-port target socket; requests are served
// in order of arrival cycle, same-cycle requests by port (fixed priority). A burst occupies the
// controller for ceil(bytes / bytes_per_cycle) PL cycles after it starts, and its response returns
// latency_cycles after that; the delay is returned in the TLM call and the initiator waits for it.
// The memory holds real bytes.
#pragma once

#include <tlm_utils/multi_passthrough_target_socket.h>

#include <cstdint>
#include <systemc>
#include <tlm>
#include <vector>

#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "config.hpp"

namespace binofeat::model {

// Address map: four frame banks (two per camera) from 0, the result ring at kResultBase.
struct AddressMap {
    std::uint64_t frame_bytes = 0;
    std::uint64_t bank(int camera, int b) const {
        return (static_cast<std::uint64_t>(camera) * 2 + b) * frame_bytes;
    }
    static constexpr std::uint64_t kResultBase = 0x10000000;
    static constexpr std::uint64_t kResultBytes = 1 << 20;
};

class Ddr : public sc_core::sc_module {
  public:
    tlm_utils::multi_passthrough_target_socket<Ddr> axi;

    Ddr(sc_core::sc_module_name name, const Clock& pl, const AxiDdrConfig& cfg,
        const AddressMap& map, Stats& stats, Tracer& tracer);

    std::uint64_t bytes_read() const { return bytes_read_; }
    std::uint64_t bytes_written() const { return bytes_written_; }
    std::uint64_t busy_cycles() const { return busy_cycles_; }

  private:
    struct Request {
        int port = 0;
        std::uint64_t arrival = 0, start = 0, occupancy = 0;
        unsigned length = 0;
        bool granted = false;
    };
    void b_transport(int port, tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    void arbitrate();
    std::uint8_t* locate(std::uint64_t address, unsigned length);

    const Clock& pl_;
    AxiDdrConfig cfg_;
    AddressMap map_;
    Stats& stats_;
    std::vector<std::uint8_t> frames_, results_;
    std::uint64_t next_free_ = 0;  // first cycle the controller is free
    std::vector<Request*> round_;  // requests of the current arbitration round
    std::uint64_t bytes_read_ = 0, bytes_written_ = 0, busy_cycles_ = 0;
    Probe busy_, reading_, writing_;
};

// The ping-pong frame buffers: explicit bank state per camera plus an event. A camera frame
// gets a bank in every camera or in none (the pair is dropped and counted), so left and right
// stay paired. A bank is written by capture, then read by the rectifier, then free again.
class FrameBuffers : public sc_core::sc_module {
  public:
    enum class State { Free, Writing, Ready, Reading };
    struct Pair {
        int camera_frame = 0;
        int bank[2] = {-1, -1};
        sc_core::sc_time first_pixel;
        sc_core::sc_time capture_start[2], capture_end[2];
    };

    FrameBuffers(sc_core::sc_module_name name, int cameras, Stats& stats, Tracer& tracer);

    // At a camera's start of frame: its bank for this frame, or -1 if the frame is dropped.
    int acquire(int camera, int camera_frame, const sc_core::sc_time& first_pixel);
    // Capture finished writing (ok) or lost data (overflow): the bank is Ready or Free.
    void complete(int camera, int camera_frame, int bank, bool ok, const sc_core::sc_time& start,
                  const sc_core::sc_time& end);
    // Blocks until the oldest captured frame is Ready in every camera; marks its banks Reading.
    Pair wait_pair();
    void release(int camera, int bank);

  private:
    struct Pending {
        Pair pair;
        int done = 0;
        bool ok = true;
    };
    void set_state(int camera, int bank, State s);

    int cameras_;
    Stats& stats_;
    State state_[2][2] = {{State::Free, State::Free}, {State::Free, State::Free}};
    std::vector<Pending> queue_;
    int decided_frame_ = -1;
    int decided_bank_[2] = {-1, -1};
    sc_core::sc_event changed_;
    Probe probe_[2][2];
};

}  // namespace binofeat::model
