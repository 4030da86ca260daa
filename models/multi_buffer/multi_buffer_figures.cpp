#include "multi_buffer_figures.hpp"

#include "common/figures.hpp"

namespace binofeat::model {

void register_multi_buffer_figures(FigureRegistry& registry) {
    const char* block = "multi_buffer";
    registry.add_buffer("buffers.multi_buffer.section<n>", "records",
                        "section n (0..4) of key-point records", block);
    registry.add("counters.records_dropped", "records",
                 "key-point records a full section could not hold", block);
    registry.add("features.left", "features", "left-image features the extractor wrote", block);
    registry.add("features.right", "features", "right-image features the extractor wrote", block);
    registry.add("features.dropped", "records", "records a full section could not hold", block);
    registry.add("frames[].features_<side>", "features",
                 "the frame's features of image <side> (L, R) the section holds", block);
    registry.add("frames[].dropped_<side>", "records",
                 "the frame's records of image <side> a full section could not hold", block);
}

}  // namespace binofeat::model
