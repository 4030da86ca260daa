#include "ethernet/ethernet.hpp"

namespace binofeat::model {

EthernetMac::EthernetMac(sc_core::sc_module_name name, const EthernetConfig& cfg, Stats& stats,
                         Tracer& tracer)
    : sc_module(name),
      arm2eth("arm2eth"),
      cfg_(cfg),
      stats_(stats),
      byte_ps_(8e6 / cfg.rate_mbps),
      activity_(stats.activity(basename(), tracer.probe(basename(), "tx", 1))) {
    arm2eth.register_b_transport(this, &EthernetMac::accept);
    queue_probe_ = tracer.probe(basename(), "queue", 8);
    queue_fill_ = Stats::Level(stats, std::string(basename()) + ".queue");
    frame_ = tracer.probe(basename(), "frame", 16);
    SC_HAS_PROCESS(EthernetMac);
    SC_THREAD(run);
}

void EthernetMac::accept(tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    if (delay != sc_core::SC_ZERO_TIME) sc_core::wait(delay);
    delay = sc_core::SC_ZERO_TIME;
    while (static_cast<int>(queue_.size()) >= cfg_.queue_packets) sc_core::wait(popped_);
    queue_.emplace_back(p.get_data_ptr(), p.get_data_ptr() + p.get_data_length());
    queue_probe_.set(queue_.size());
    queue_fill_.set(static_cast<std::uint64_t>(cfg_.queue_packets), queue_.size(),
                    sc_core::sc_time_stamp());
    pushed_.notify(sc_core::SC_ZERO_TIME);
    p.set_response_status(tlm::TLM_OK_RESPONSE);
}

void EthernetMac::run() {
    sc_core::sc_time line_free = sc_core::SC_ZERO_TIME;
    while (true) {
        while (queue_.empty()) sc_core::wait(pushed_);
        if (line_free > sc_core::sc_time_stamp())
            sc_core::wait(line_free - sc_core::sc_time_stamp());
        const sc_core::sc_time start = sc_core::sc_time_stamp();
        const std::vector<std::uint8_t>& payload = queue_.front();
        std::vector<std::uint8_t> frame = udp_frame(payload, ip_id_++);
        const std::size_t wire = 8 + std::max<std::size_t>(frame.size(), 60) + 4;
        // Rounded to the kernel's picosecond once per frame, not per byte (a byte of a line
        // rate such as 300 Mb/s is no whole number of picoseconds).
        const sc_core::sc_time last_byte = start + wire_time(wire);
        line_free = start + wire_time(wire + 12);
        PayloadView view;
        parse_payload(payload.data(), payload.size(), view);
        if (on_sent) on_sent({start.value(), std::move(frame)});
        activity_.add(start, last_byte);
        frame_.set(static_cast<std::uint64_t>(view.frame), start);
        stats_.stage(basename(), view.frame, start, last_byte);
        sc_core::wait(last_byte - start);
        queue_.pop_front();
        queue_probe_.set(queue_.size());
        queue_fill_.set(static_cast<std::uint64_t>(cfg_.queue_packets), queue_.size(),
                        sc_core::sc_time_stamp());
        popped_.notify(sc_core::SC_ZERO_TIME);
        if (view.last) stats_.frame_done(view.frame, last_byte);
    }
}

}  // namespace binofeat::model
