// The DMA's own figures in stats.json (models/common/figures.hpp).
#include "common/figures.hpp"
#include "dma_config.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const DmaConfig&) {
    registry.add("counters.dma.results_dropped", "words",
                 "result words the full result ring could not take", "dma");
    registry.add("frames[].results", "words", "result words the frame wrote into the result ring",
                 "dma");
    registry.add("frames[].results_dropped", "words",
                 "the frame's result words the full ring could not take", "dma");
    registry.add("stages.dma.stalled_cycles.result_ring", "cycles",
                 "waited for the ARM to free room in the result ring", "dma");
    registry.add("stages.dma.stalled_cycles.burst_buffers", "cycles",
                 "the intake waited for a free burst buffer", "dma");
    registry.add("stages.dma.stalled_cycles.descriptor_queue", "cycles",
                 "a finished frame waited for a free descriptor", "dma");
}

}  // namespace binofeat::model
