// The camera's own figures in stats.json (models/common/figures.hpp).
#include "camera_config.hpp"
#include "common/figures.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const CameraConfig&) {
    registry.add("stages.camera_<side>.busy_cycles", "cycles",
                 "cycles the sensor spent on frames the SoC took (a frame period each, from its "
                 "VSYNC)",
                 "camera");
}

}  // namespace binofeat::model
