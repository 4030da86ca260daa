// The rectifier with its output engine as a cycle-level twin (check mode; rectifier_base.hpp has
// the block): one SC_METHOD per lane, stepped by the PL clock, driving TVALID, TDATA, TUSER
// (start of frame) and TLAST (end of line) of a StreamWires bundle and sampling TREADY. It takes
// the rows the shared read engine put in the line buffer; its timing is its own: a row starts in
// the first cycle its source rows (and LUT entries) are there and the previous row has left, and
// a beat moves in each cycle in which TVALID and TREADY are high (each side sees that at the next
// edge).
#pragma once

#include <memory>
#include <vector>

#include "common/clock_tick.hpp"
#include "common/stream_wires.hpp"
#include "rectifier/rectifier_base.hpp"

namespace binofeat::model {

class RectifierCycle : public RectifierBase {
  public:
    // One AXI4-Stream output per lane, as signals.
    StreamWires& stream_wires(int lane) { return emitters_[static_cast<std::size_t>(lane)]->wires; }
    StreamOutput output(int lane) override { return &stream_wires(lane); }

    // Rectifier's parameters, and the PL clock of the twin (`clock`).
    RectifierCycle(sc_core::sc_module_name name, const RectifierConfig& cfg, int width, int height,
                   int cameras, int lanes, const AxiPort& port, const Clock& pl,
                   const AddressMap& map, FrameBuffers& buffers, const RectifyMap* maps[2],
                   Stats& stats, Tracer& tracer, const ClockTick& clock);

  private:
    // A lane's output engine.
    struct Emitter {
        StreamWires wires;
        std::shared_ptr<Job> job;  // the image being sent
        int y = 0, x = 0;          // the row and the beat being offered
        bool emitting = false;
        bool lut_waiting = false;  // the row's source rows are there, its LUT entries not yet
        std::uint64_t offered = 0, image_start = 0, lut_from = 0;  // cycles
        std::vector<std::uint8_t> row;
        Probe valid, ready;
    };
    void emit(int lane);
    void emit_0() { emit(0); }
    void emit_1() { emit(1); }
    // The beat offered in the cycle that ended at edge c moved; at the row's end the row leaves.
    void beat_moved(Lane& lane, Emitter& e, std::uint64_t c);
    // Finds the next row to offer at edge c; false if there is none yet (the method then waits).
    bool next_row(Lane& lane, Emitter& e, std::uint64_t c);
    void start_row(Lane& lane, Emitter& e, std::uint64_t cycle);
    void drive(Emitter& e, std::uint64_t c);

    const ClockTick& clock_;
    std::vector<std::unique_ptr<Emitter>> emitters_;
};

}  // namespace binofeat::model
