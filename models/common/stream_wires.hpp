// An AXI4-Stream link at the level of clocked signals (the check mode's twin): TVALID, TREADY,
// TDATA and the side-band TUSER (start of frame) and TLAST (end of line), plus the position
// of the beat, which the hardware's counters would hold. A beat moves in the cycle in which
// valid and ready are both high; each side samples that at the next clock edge.
#pragma once

#include <systemc>

namespace binofeat::model {

struct StreamWires {
    sc_core::sc_signal<bool> valid{"tvalid"}, ready{"tready"};
    sc_core::sc_signal<int> data{"tdata"};
    sc_core::sc_signal<bool> sof{"tuser"}, eol{"tlast"}, eof{"eof"};
    sc_core::sc_signal<int> frame{"frame"}, camera{"camera"}, line{"line"}, column{"column"};
};

}  // namespace binofeat::model
