// The multi buffer's section count, without SystemC: the module (multi_buffer.hpp) and its
// resource estimate (multi_buffer_resources.cpp) both size themselves by it.
#pragma once

namespace binofeat::model {

// Sections in the ring: two written (the next frame's left and right) while three are read
// (RP previous left, RL current left, RR current right).
constexpr int kMultiBufferSections = 5;

}  // namespace binofeat::model
