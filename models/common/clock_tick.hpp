// The PL clock of the cycle-level twin: an event at every rising edge. It is notified from a
// method that the kernel wakes at each edge's time (a timed wake-up), so the blocks clocked by
// it act in the first delta of the edge, as the default mode's threads do when their timed
// waits end: where the twin and the shared blocks meet (the line buffer, the multi buffer, the
// Tx FIFO), their actions of one cycle come in the same order in both modes.
#pragma once

#include <systemc>

namespace binofeat::model {

class ClockTick : public sc_core::sc_module {
  public:
    ClockTick(sc_core::sc_module_name name, const sc_core::sc_time& period)
        : sc_module(name), period_(period) {
        SC_HAS_PROCESS(ClockTick);
        SC_METHOD(tick);  // the first edge at time 0
    }
    const sc_core::sc_event& posedge_event() const { return edge_; }
    // Whether the current activation is the clock edge's.
    bool posedge() const { return edge_.triggered(); }

  private:
    void tick() {
        edge_.notify();
        next_trigger(period_);
    }
    sc_core::sc_time period_;
    sc_core::sc_event edge_;
};

}  // namespace binofeat::model
