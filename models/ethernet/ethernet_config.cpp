#include "ethernet_config.hpp"

#include "io/params.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, EthernetConfig& c) {
    t.add("ethernet.rate_mbps", &c.rate_mbps, 1, 100000, "Mb/s", "Ethernet line rate");
    t.add("ethernet.max_payload", &c.max_payload, 18, 1472, "bytes", "UDP payload per packet");
    t.add("ethernet.queue_packets", &c.queue_packets, 1, 4096, "packets", "MAC transmit queue");
}

}  // namespace binofeat::model
