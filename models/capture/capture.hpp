// Image capture: DVP in, AXI4 bursts out. At VSYNC it asks the ping-pong buffers for a bank;
// each complete line crosses into the PL clock and waits in a line FIFO until it has been
// written to DDR. A line that finds the FIFO full is lost: the frame is aborted (its queued
// lines are flushed unwritten) and its bank freed, and the loss is counted.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <deque>
#include <functional>
#include <systemc>
#include <tlm>
#include <vector>

#include "capture_config.hpp"
#include "common/address_map.hpp"
#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/registers.hpp"
#include "common/stats.hpp"
#include "common/stream.hpp"
#include "common/tracer.hpp"
#include "frame_buffers/frame_buffers.hpp"

namespace binofeat::model {

class Capture : public sc_core::sc_module {
  public:
    StreamTargetSocket<Capture> cam2cap;  // DVP
    tlm_utils::simple_initiator_socket<Capture> cap2ddr;
    tlm_utils::simple_target_socket<RegisterFile> regs;  // AXI-Lite

    // The facts of the rest of the SoC it needs: the image width, whether the camera is in
    // trigger mode (the left capture then drives the trigger line), the processor's AXI-Lite
    // access time (arm.reg_access_cycles) and the HP port it writes through.
    Capture(sc_core::sc_module_name name, int camera, const CaptureConfig& cfg, int width,
            bool triggered, int register_access_cycles, const AxiPort& port, const Clock& pl,
            const AddressMap& map, FrameBuffers& buffers, Stats& stats, Tracer& tracer);
    // Called when CTRL.ENABLE is written: the sensor-enable line to the camera.
    std::function<void()> on_enable;
    // Trigger mode, left capture only: the trigger line of both sensors. It fires once for
    // every frame for which a bank is free in every camera.
    std::function<void()> on_trigger;

  private:
    struct LineJob {
        int frame, bank, y;
        std::uint64_t ready_cycle;
        bool ok;  // end-of-frame marker (y < 0): whether every line made it
        std::vector<std::uint8_t> bytes;
    };
    void stream(int, StreamTransfer& t, sc_core::sc_time& delay);
    void cdc();
    void writer();
    void trigger();
    void lost_line();
    void level(const sc_core::sc_time& t);

    int camera_;
    std::string name_;
    CaptureConfig cfg_;
    int width_;
    AxiPort port_;
    const Clock& pl_;
    AddressMap map_;
    FrameBuffers& buffers_;
    Stats& stats_;
    RegisterFile regfile_;
    bool enabled_ = false;
    int frame_ = -1, bank_ = -1;
    std::vector<std::uint8_t> line_;
    std::deque<LineJob> crossing_;  // lines on their way into the PL clock domain
    sc_core::sc_event crossed_;
    std::deque<LineJob> fifo_;
    sc_core::sc_event pushed_;
    sc_core::sc_time last_response_;  // of the writes issued so far
    int aborted_frame_ = -1;          // camera frame that lost a line
    int lines_ = 0;                   // line jobs in the FIFO (markers take no space)
    AxiInFlight in_flight_;           // the master's bursts waiting for their response
    Activity& activity_;
    Probe fifo_level_, bank_probe_;
    Stats::Level fifo_fill_;
    std::vector<std::vector<std::uint8_t>> spare_lines_;  // written lines' buffers, for reuse
};

}  // namespace binofeat::model
