#include "dma_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, DmaConfig& c) {
    t.add("dma.ring_bytes", &c.ring_bytes, 256, 1 << 30, "bytes",
          "DDR result ring (multiple of the burst size)");
}

}  // namespace binofeat::model
