#include "frame_buffers_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, FrameBuffersConfig& c) {
    t.add("frame_buffers.banks", &c.banks, 2, 8, "banks",
          "frame buffers per camera in DDR (2: ping-pong)");
    t.add("frame_buffers.policy", &c.policy, {"drop_newest", "overwrite_oldest"},
          "a frame that finds no free bank is dropped, or overwrites the oldest waiting frame");
}

}  // namespace binofeat::model
