// The Tx FIFO's own figures in stats.json (models/common/figures.hpp).
#include "common/figures.hpp"
#include "tx_fifo_config.hpp"

namespace binofeat::model {

void register_figures(FigureRegistry& registry, const TxFifoConfig&) {
    registry.add_buffer("buffers.tx_fifo", "words", "the Tx FIFO of result words", "tx_fifo");
}

}  // namespace binofeat::model
