#include "tx_fifo_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, TxFifoConfig& c) {
    t.add("tx_fifo.depth", &c.depth, 1, 1 << 20, "words", "Tx FIFO depth");
}

}  // namespace binofeat::model
