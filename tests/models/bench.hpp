// What the blocks' test benches share (tests/models/<block>/).
#pragma once

#include "frame_buffers/frame_buffers.hpp"

namespace binofeat::model::test {

// A frame bank's state as one letter: - free, W writing, F full (ready), R reading.
inline char letter(FrameBuffers::State s) {
    switch (s) {
        case FrameBuffers::State::Free:
            return '-';
        case FrameBuffers::State::Writing:
            return 'W';
        case FrameBuffers::State::Ready:
            return 'F';
        case FrameBuffers::State::Reading:
            return 'R';
    }
    return '?';
}

}  // namespace binofeat::model::test
