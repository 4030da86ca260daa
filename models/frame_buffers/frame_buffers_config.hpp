// The configuration of the DDR frame banks per camera and what a frame that finds none free does
// (docs/parameters.md).
#pragma once

#include <string>

#include "common/registration.hpp"

namespace binofeat::model {

struct FrameBuffersConfig {
    int banks = 2;                       // frame buffers per camera (2: ping-pong)
    std::string policy = "drop_newest";  // or "overwrite_oldest" (a full set of banks)
};

// Binds the fields to the `frame_buffers.*` parameters.
void register_params(ParamTable& t, FrameBuffersConfig& c);
// Describes the block's own figures of stats.json (frame_buffers_figures.cpp).
void register_figures(FigureRegistry& registry, const FrameBuffersConfig& c);

}  // namespace binofeat::model
