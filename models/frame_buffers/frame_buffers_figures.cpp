// The frame buffers's own figures in stats.json (models/common/figures.hpp).
#include "common/figures.hpp"
#include "frame_buffers_config.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const FrameBuffersConfig&) {
    registry.add("counters.camera_frames", "frames",
                 "camera frames that reached the frame buffers (taken, dropped or overwritten)",
                 "frame_buffers");
    registry.add("counters.frames_dropped_no_bank", "frames",
                 "camera frames that found no free bank (drop_newest)", "frame_buffers");
    registry.add("counters.frames_overwritten", "frames",
                 "waiting frames a newer one overwrote (overwrite_oldest)", "frame_buffers");
    registry.add("counters.frames_dropped_overflow", "frames",
                 "camera frames lost to a capture overflow", "frame_buffers");
}

}  // namespace binofeat::model
