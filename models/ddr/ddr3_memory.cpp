#include "ddr/ddr3_memory.hpp"

#include <algorithm>
#include <boost/histogram.hpp>
#include <string>
#include <utility>

#include "ddr3_default.hpp"  // generated from configs/ddr3/zc706_ddr3_1066_x32.cfg

namespace binofeat::model {

namespace {
namespace bh = boost::histogram;
// Dense 64-bit counts: a fill is an increment (the default storage checks its cell's type).
using LatencyHistogram = decltype(bh::make_histogram_with(
    std::vector<std::uint64_t>(), bh::axis::integer<std::int64_t>(0, 1 << 14)));

// The first edge of `pl` at or after the kernel time value `value`.
std::uint64_t edge_at_or_after(const Clock& pl, std::uint64_t value) {
    const std::uint64_t period = pl.period().value();
    return (value + period - 1) / period;
}
}  // namespace

struct Ddr3Memory::Channels {
    std::uint64_t read_free = 0, write_free = 0;  // the channels' first free PL cycle
    std::uint64_t bytes_read = 0, bytes_written = 0, transactions = 0;
    std::uint64_t hits = 0, misses = 0, conflicts = 0;
    LatencyHistogram latency = bh::make_histogram_with(std::vector<std::uint64_t>(),
                                                       bh::axis::integer<std::int64_t>(0, 1 << 14));
    double latency_sum = 0;
    std::uint64_t latency_max = 0;
    Activity* read_busy = nullptr;
    Activity* write_busy = nullptr;
};

Ddr3Timing ddr3_timing(const DdrConfig& cfg) {
    if (!cfg.timing.empty()) return load_ddr3_timing(cfg.timing);
    return parse_ddr3_timing(kDefaultDdr3Timing, "configs/ddr3/zc706_ddr3_1066_x32.cfg");
}

Ddr3Memory::Ddr3Memory(sc_core::sc_module_name name, const Clock& pl, const DdrConfig& cfg,
                       const AddressMap& map, Stats& stats, Tracer& tracer)
    : Ddr(name, pl, cfg, map, stats, tracer), device_(ddr3_timing(cfg)), round_([this](Request& r) {
          r.access = device_.access(r.address, r.length, r.write, pl_.at(r.start).value());
          // Traced in the controller's order: a burst's data phase starting where the previous
          // one's ends shows as the new burst, whichever requester the kernel resumes first.
          trace_data(r, ps_time(r.access.first_data_ps), ps_time(r.access.data_end_ps));
          if (!r.write) {
              const auto w = static_cast<std::uint64_t>(cfg_.beat_bytes);
              r.read_end = read_channel(*channels_.at(static_cast<std::size_t>(r.port)), r,
                                        (r.address % w + r.length + w - 1) / w);
          }
      }) {}

Ddr3Memory::~Ddr3Memory() = default;

void Ddr3Memory::port_added(const Port& port) {
    auto c = std::make_unique<Channels>();
    const std::string block = basename();
    const std::string base = block + "." + port.name;
    c->read_busy = &stats_.activity(base + ".read", tracer_.probe(block, port.name + "_read", 1));
    c->write_busy =
        &stats_.activity(base + ".write", tracer_.probe(block, port.name + "_write", 1));
    stats_.part_of(base + ".read", block);
    stats_.part_of(base + ".write", block);
    channels_.push_back(std::move(c));
}

// AXI3: at most 16 beats of at most the port's width, INCR, no crossing of a 4 KB boundary
// (checked when the master attached its AxiAttributes).
bool Ddr3Memory::burst_allowed(const tlm::tlm_generic_payload& p) const {
    const auto* a = p.get_extension<AxiAttributes>();
    if (a == nullptr) return true;
    const std::uint64_t at = p.get_address();
    const unsigned len = p.get_data_length();
    const bool crosses = at / kAxiBoundary != (at + len - 1) / kAxiBoundary;
    return a->beats <= 16 && a->beat_bytes <= static_cast<unsigned>(cfg_.beat_bytes) &&
           a->burst == AxiAttributes::Burst::Incr &&
           static_cast<std::uint64_t>(a->beats) * a->beat_bytes >= at % a->beat_bytes + len &&
           !crosses;
}

// In cycles and kernel time values (Clock::value_at, ps_value); an sc_time only for what leaves
// the model: the delays, and a traced probe's edges.
std::uint64_t Ddr3Memory::transact(const Burst& burst, tlm::tlm_generic_payload& p,
                                   sc_core::sc_time& delay) {
    Channels& port = *channels_.at(static_cast<std::size_t>(burst.port));
    Request r(burst);
    const auto w = static_cast<std::uint64_t>(cfg_.beat_bytes);
    const std::uint64_t beats = (r.address % w + r.length + w - 1) / w;  // a partial first beat too
    // A write's data crosses the port's write channel first, one beat per cycle; the call
    // returns when the port has taken the last beat, and the controller takes the burst then.
    r.start = r.arrival;
    if (r.write) {
        r.start = std::max(r.arrival, port.write_free) + beats;
        port.write_free = r.start;
        port.write_busy->add(pl_.value_at(r.start - beats), pl_.value_at(r.start));
    }
    r.arrival = r.start;  // the controller's order: when it has the request
    round_.join_at(r, pl_.at(r.start));
    const Ddr3Access& a = r.access;
    port.hits += static_cast<std::uint64_t>(a.row_hits);
    port.misses += static_cast<std::uint64_t>(a.row_misses);
    port.conflicts += static_cast<std::uint64_t>(a.row_conflicts);
    const std::uint64_t first_data = ps_value(a.first_data_ps), data_end = ps_value(a.data_end_ps);
    // The device is busy from when the controller took the burst to its last data beat.
    activity_.add(pl_.value_at(r.start), data_end);
    std::uint64_t response = 0;
    if (r.write) {
        response = edge_at_or_after(pl_, data_end);
        port.bytes_written += r.length;
    } else {
        response = r.read_end;
        port.bytes_read += r.length;
    }
    response += static_cast<std::uint64_t>(cfg_.latency_cycles);
    ++port.transactions;
    count_latency(port, response - (r.write ? r.start - beats : r.start));
    delay = pl_.at(response) - sc_core::sc_time_stamp();
    if (auto* timing = p.get_extension<AxiTiming>())
        timing->data_end = r.write ? sc_core::SC_ZERO_TIME : delay;
    return first_data;
}

// The read data crosses the port's read channel as it comes, one beat per cycle: from the PL edge
// of the first DRAM beat (or when the channel is free), to no earlier than the first PL edge at
// or after the last DRAM beat.
std::uint64_t Ddr3Memory::read_channel(Channels& c, const Request& r, std::uint64_t beats) {
    const std::uint64_t first_data = ps_value(r.access.first_data_ps);
    const std::uint64_t data_end = ps_value(r.access.data_end_ps);
    const std::uint64_t from = std::max(edge_at_or_after(pl_, first_data), c.read_free);
    const std::uint64_t end = std::max(from + beats, edge_at_or_after(pl_, data_end));
    c.read_free = end;
    c.read_busy->add(pl_.value_at(from), pl_.value_at(end));
    return end;
}

void Ddr3Memory::count_latency(Channels& c, std::uint64_t latency) {
    c.latency(static_cast<std::int64_t>(latency));
    c.latency_sum += static_cast<double>(latency);
    c.latency_max = std::max(c.latency_max, latency);
}

void Ddr3Memory::add_figures(nlohmann::ordered_json& j, const sc_core::sc_time& end) const {
    j["device"] = device_figures(end);
    nlohmann::ordered_json by_port = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < channels_.size(); ++i)
        by_port[ports()[i].name] = port_figures(ports()[i], *channels_[i], end);
    j["ports"] = by_port;
}

nlohmann::ordered_json Ddr3Memory::device_figures(const sc_core::sc_time& end) const {
    const Ddr3Timing& t = device_.timing();
    const double seconds = end.to_seconds();
    const double end_ps = static_cast<double>(end.value());
    const std::uint64_t all = device_.row_hits() + device_.row_misses() + device_.row_conflicts();
    const double busy_ps = static_cast<double>(activity_.total_ps());
    return {
        {"part", t.part},
        {"peak_MBps", t.peak_bytes_per_ps() * 1e6},
        {"data_MBps", seconds > 0 ? bytes_moved() / seconds / 1e6 : 0.0},
        {"data_bus_utilisation", end_ps > 0 ? device_.data_busy_ps() / end_ps : 0.0},
        {"efficiency", busy_ps > 0 ? static_cast<double>(device_.data_busy_ps()) / busy_ps : 0.0},
        {"refreshes", device_.refreshes()},
        {"refresh_share", end_ps > 0 ? device_.refresh_ps() / end_ps : 0.0},
        {"row_hits", device_.row_hits()},
        {"row_misses", device_.row_misses()},
        {"row_conflicts", device_.row_conflicts()},
        {"row_hit_rate", all ? static_cast<double>(device_.row_hits()) / all : 0.0},
        {"page_policy", t.page_policy},
        {"address_mapping", t.address_mapping}};
}

nlohmann::ordered_json Ddr3Memory::port_figures(const Port& port, const Channels& c,
                                                const sc_core::sc_time& end) const {
    const double seconds = end.to_seconds();
    const double end_ps = static_cast<double>(end.value());
    nlohmann::ordered_json latency;
    latency["samples"] = c.transactions;
    if (c.transactions > 0) {
        latency["mean"] = c.latency_sum / static_cast<double>(c.transactions);
        for (const auto& [key, q] :
             {std::pair<const char*, double>{"p50", 0.50}, {"p95", 0.95}, {"p99", 0.99}}) {
            const auto want = static_cast<double>(c.transactions) * q;
            double seen = 0;
            std::int64_t value = 1 << 14;  // in the overflow bin
            for (auto&& bin : bh::indexed(c.latency)) {
                seen += *bin;
                if (seen >= want) {
                    value = bin.bin();
                    break;
                }
            }
            latency[key] = value;
        }
        latency["max"] = c.latency_max;
    }
    const std::uint64_t n = c.hits + c.misses + c.conflicts;
    const double bytes = static_cast<double>(c.bytes_read + c.bytes_written);
    return {{"master", port.master},
            {"bytes_read", c.bytes_read},
            {"bytes_written", c.bytes_written},
            {"MBps", seconds > 0 ? bytes / seconds / 1e6 : 0.0},
            {"peak_MBps", cfg_.beat_bytes * pl_.mhz()},
            {"read_channel_utilisation",
             end_ps > 0 ? static_cast<double>(c.read_busy->total_ps()) / end_ps : 0.0},
            {"write_channel_utilisation",
             end_ps > 0 ? static_cast<double>(c.write_busy->total_ps()) / end_ps : 0.0},
            {"transactions", c.transactions},
            {"latency_cycles", latency},
            {"row_hit_rate", n ? static_cast<double>(c.hits) / n : 0.0}};
}

}  // namespace binofeat::model
