#include "ddr/ddr.hpp"

#include <algorithm>
#include <boost/histogram.hpp>
#include <cmath>
#include <cstring>
#include <string>

#include "ddr3_default.hpp"  // generated from configs/ddr3/zc706_ddr3_1066_x32.cfg

namespace binofeat::model {

AxiPort axi_port(const DdrConfig& cfg) {
    return {static_cast<unsigned>(cfg.beat_bytes), static_cast<unsigned>(cfg.burst_beats),
            static_cast<unsigned>(cfg.outstanding)};
}

namespace {
namespace bh = boost::histogram;
// Dense 64-bit counts: a fill is an increment (the default storage checks its cell's type).
using LatencyHistogram = decltype(bh::make_histogram_with(
    std::vector<std::uint64_t>(), bh::axis::integer<std::int64_t>(0, 1 << 14)));
}  // namespace

struct Ddr::Port {
    std::string name, master;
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

Ddr::Ddr(sc_core::sc_module_name name, const Clock& pl, const DdrConfig& cfg, const AddressMap& map,
         Stats& stats, Tracer& tracer)
    : sc_module(name),
      axi("axi"),
      pl_(pl),
      cfg_(cfg),
      map_(map),
      stats_(stats),
      tracer_(tracer),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))) {
    axi.register_b_transport(this, &Ddr::b_transport);
    frames_.assign(map.frames_bytes(), 0);
    results_.assign(map.result_bytes, 0);
    luts_.assign(2 * map.lut_bytes, 0);
    if (cfg.ddr3()) device_ = std::make_unique<Ddr3Device>(ddr3_timing(cfg));
    reading_ = tracer.probe(basename(), "read_port", 4);
    writing_ = tracer.probe(basename(), "write_port", 4);
}

Ddr::~Ddr() = default;

void Ddr::add_port(const std::string& port, const std::string& master) {
    auto p = std::make_unique<Port>();
    p->name = port;
    p->master = master;
    if (!cfg_.ddr3()) {  // the ideal model has no ports
        ports_.push_back(std::move(p));
        return;
    }
    const std::string base = std::string(basename()) + "." + port;
    p->read_busy = &stats_.activity(base + ".read", tracer_.probe(basename(), port + "_read", 1));
    p->write_busy =
        &stats_.activity(base + ".write", tracer_.probe(basename(), port + "_write", 1));
    stats_.part_of(base + ".read", basename());
    stats_.part_of(base + ".write", basename());
    ports_.push_back(std::move(p));
}

void Ddr::preload(std::uint64_t address, const std::vector<std::uint8_t>& bytes) {
    if (bytes.empty()) return;
    std::uint8_t* mem = locate(address, static_cast<unsigned>(bytes.size()));
    if (mem == nullptr) throw std::logic_error("ddr: preload outside memory");
    std::memcpy(mem, bytes.data(), bytes.size());
}

std::uint8_t* Ddr::locate(std::uint64_t a, unsigned len) {
    auto in = [&](std::uint64_t base, std::vector<std::uint8_t>& region) -> std::uint8_t* {
        if (a >= base && len <= region.size() && a - base <= region.size() - len)
            return region.data() + (a - base);
        return nullptr;
    };
    if (std::uint8_t* m = in(0, frames_)) return m;
    if (std::uint8_t* m = in(AddressMap::kResultBase, results_)) return m;
    return in(AddressMap::kLutBase, luts_);
}

// What the target takes: INCR bursts (streaming width = length) within one region; byte
// enables are honoured (only the enabled bytes move). With the DDR3 path, a master's AXI attributes
// must obey AXI3 (at most 16 beats of at most the port's width, no crossing of a 4 KB boundary).
bool Ddr::check(int port, tlm::tlm_generic_payload& p) {
    (void)port;
    const unsigned len = p.get_data_length();
    if (p.get_command() == tlm::TLM_IGNORE_COMMAND) {
        p.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
        return false;
    }
    if (len == 0 || p.get_streaming_width() != len) {
        p.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
        return false;
    }
    if (p.get_byte_enable_ptr() != nullptr && p.get_byte_enable_length() == 0) {
        p.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
        return false;
    }
    if (device_) {  // the DDR3 path
        const auto* a = p.get_extension<AxiAttributes>();
        const std::uint64_t at = p.get_address();
        const bool crosses = at / kAxiBoundary != (at + len - 1) / kAxiBoundary;
        if (a != nullptr &&
            (a->beats > 16 || a->beat_bytes > static_cast<unsigned>(cfg_.beat_bytes) ||
             a->burst != AxiAttributes::Burst::Incr ||
             static_cast<std::uint64_t>(a->beats) * a->beat_bytes < at % a->beat_bytes + len ||
             crosses)) {
            p.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
            return false;
        }
    }
    return true;
}

void Ddr::move_data(tlm::tlm_generic_payload& p, std::uint8_t* mem) {
    const unsigned len = p.get_data_length();
    const unsigned char* be = p.get_byte_enable_ptr();
    std::uint8_t* from = p.is_read() ? mem : p.get_data_ptr();
    std::uint8_t* to = p.is_read() ? p.get_data_ptr() : mem;
    if (be == nullptr) {
        std::memcpy(to, from, len);
    } else {  // only the enabled bytes move (the pattern repeats over the data)
        const unsigned n = p.get_byte_enable_length();
        for (unsigned i = 0; i < len; ++i)
            if (be[i % n] == TLM_BYTE_ENABLED) to[i] = from[i];
    }
    (p.is_read() ? bytes_read_ : bytes_written_) += len;
}

// Requests made in the same delta cycle form one arbitration round: the first requester to
// resume after one delta grants them all, by arrival cycle and then port number (fixed
// priority: capture L, capture R, rectifier, DMA, processor), so the order in which SystemC
// happens to run the initiators' processes never decides who goes first.
void Ddr::arbitrate() {
    // A stable insertion sort: a round holds a few requests, and std::stable_sort would
    // allocate its buffer for each.
    const auto before = [](const Request* a, const Request* b) {
        if (a->arrival != b->arrival) return a->arrival < b->arrival;
        return a->port != b->port ? a->port < b->port : a->id < b->id;
    };
    for (std::size_t i = 1; i < round_.size(); ++i) {
        Request* r = round_[i];
        std::size_t j = i;
        for (; j > 0 && before(r, round_[j - 1]); --j) round_[j] = round_[j - 1];
        round_[j] = r;
    }
    for (Request* r : round_) {
        if (device_) {
            r->access = device_->access(r->address, r->length, r->write, pl_.at(r->start).value());
        } else {
            r->start = std::max(r->arrival, next_free_);
            r->occupancy = static_cast<std::uint64_t>(std::ceil(r->length / cfg_.bytes_per_cycle));
            next_free_ = r->start + r->occupancy;
        }
        r->granted = true;
    }
    round_.clear();
}

// A round closes once a delta cycle has passed in which no request joined it: requests that
// other requests' completions cause within the same time step (a row read that frees a line,
// a slot that frees an engine) still join, so the port priority, not the order in which the
// kernel runs the processes, decides among them.
void Ddr::join_round(Request& r) {
    round_.push_back(&r);
    last_join_delta_ = sc_core::sc_delta_count();
    while (!r.granted) {
        sc_core::wait(sc_core::SC_ZERO_TIME);
        if (!r.granted && sc_core::sc_delta_count() > last_join_delta_ + 1) {
            arbitrate();
            granted_delta_ = sc_core::sc_delta_count();
        }
    }
    // Every request of a round returns in the same delta, the one after the grant, whichever
    // process granted it: what the masters do next cannot depend on who ran first.
    if (granted_delta_ == sc_core::sc_delta_count()) sc_core::wait(sc_core::SC_ZERO_TIME);
}

void Ddr::b_transport(int port, tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    if (!check(port, p)) return;
    const unsigned len = p.get_data_length();
    std::uint8_t* mem = locate(p.get_address(), len);
    if (mem == nullptr) {
        p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    Request r;
    r.port = port;
    if (const auto* a = p.get_extension<AxiAttributes>()) r.id = a->id;
    r.address = p.get_address();
    r.arrival = pl_.edge_at_or_after(sc_core::sc_time_stamp() + delay);
    r.length = len;
    r.write = p.is_write();
    const std::uint64_t data_start = device_ ? ddr3(r, p, delay) : ideal(r, p, delay);
    move_data(p, mem);
    stats_.ddr_bytes(data_start, len);
    p.set_response_status(tlm::TLM_OK_RESPONSE);
}

// Both timing models work in cycles and kernel time values (Clock::value_at, ps_value), and
// make an sc_time only for what leaves them: the delays, and a traced probe's edges.
std::uint64_t Ddr::ideal(Request& r, tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    join_round(r);
    const std::uint64_t start = r.start, end = r.start + r.occupancy;
    const std::uint64_t done = end + static_cast<std::uint64_t>(cfg_.latency_cycles);
    Probe& probe = r.write ? writing_ : reading_;
    if (probe) {
        probe.set(static_cast<std::uint64_t>(r.port) + 1, pl_.at(start));
        probe.set(0, pl_.at(end));
    }
    busy_cycles_ += r.occupancy;
    activity_.add(pl_.value_at(start), pl_.value_at(end));
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    delay = pl_.at(done) - now;
    if (auto* timing = p.get_extension<AxiTiming>()) timing->data_end = pl_.at(end) - now;
    return pl_.value_at(start);
}

std::uint64_t Ddr::ddr3(Request& r, tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    Port& port = *ports_.at(static_cast<std::size_t>(r.port));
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
    pl_.wait_until(r.start);
    r.arrival = r.start;  // the controller's order: when it has the request
    join_round(r);
    const Ddr3Access& a = r.access;
    port.hits += static_cast<std::uint64_t>(a.row_hits);
    port.misses += static_cast<std::uint64_t>(a.row_misses);
    port.conflicts += static_cast<std::uint64_t>(a.row_conflicts);
    const std::uint64_t first_data = ps_value(a.first_data_ps), data_end = ps_value(a.data_end_ps);
    // The device is busy from when the controller took the burst to its last data beat.
    activity_.add(pl_.value_at(r.start), data_end);
    Probe& probe = r.write ? writing_ : reading_;
    if (probe) {
        probe.set(static_cast<std::uint64_t>(r.port) + 1, ps_time(a.first_data_ps));
        probe.set(0, ps_time(a.data_end_ps));
    }
    const std::uint64_t pl = pl_.period().value();
    const auto edge = [pl](std::uint64_t v) { return (v + pl - 1) / pl; };  // edge_at_or_after
    std::uint64_t response = 0;
    if (r.write) {
        response = edge(data_end);
        port.bytes_written += r.length;
    } else {
        // The read data crosses the port's read channel as it comes, one beat per cycle.
        const std::uint64_t from = std::max(edge(first_data), port.read_free);
        const std::uint64_t end = std::max(from + beats, edge(data_end));
        port.read_free = end;
        port.read_busy->add(pl_.value_at(from), pl_.value_at(end));
        response = end;
        port.bytes_read += r.length;
    }
    response += static_cast<std::uint64_t>(cfg_.latency_cycles);
    ++port.transactions;
    const std::uint64_t latency = response - (r.write ? r.start - beats : r.start);
    port.latency(static_cast<std::int64_t>(latency));
    port.latency_sum += static_cast<double>(latency);
    port.latency_max = std::max(port.latency_max, latency);
    delay = pl_.at(response) - sc_core::sc_time_stamp();
    if (auto* timing = p.get_extension<AxiTiming>())
        timing->data_end = r.write ? sc_core::SC_ZERO_TIME : delay;
    return first_data;
}

nlohmann::ordered_json Ddr::figures(const sc_core::sc_time& end) const {
    using J = nlohmann::ordered_json;
    const std::uint64_t cycles = stats_.cycles(end);
    const double seconds = end.to_seconds();
    J j;
    j["model"] = cfg_.model;
    j["bytes_read"] = bytes_read_;
    j["bytes_written"] = bytes_written_;
    j["busy_cycles"] = stats_.cycles(activity_.total_ps());
    j["utilisation"] =
        cycles ? static_cast<double>(stats_.cycles(activity_.total_ps())) / cycles : 0.0;
    if (!device_) {
        j["bytes_per_cycle"] = cfg_.bytes_per_cycle;
        return j;
    }
    const Ddr3Timing& t = device_->timing();
    const double end_ps = static_cast<double>(end.value());
    const std::uint64_t all =
        device_->row_hits() + device_->row_misses() + device_->row_conflicts();
    const double peak = t.peak_bytes_per_ps() * 1e6;  // MB/s
    j["device"] = {
        {"part", t.part},
        {"peak_MBps", peak},
        {"data_MBps", seconds > 0 ? (bytes_read_ + bytes_written_) / seconds / 1e6 : 0.0},
        {"data_bus_utilisation", end_ps > 0 ? device_->data_busy_ps() / end_ps : 0.0},
        {"efficiency", activity_.total_ps() > 0 ? static_cast<double>(device_->data_busy_ps()) /
                                                      static_cast<double>(activity_.total_ps())
                                                : 0.0},
        {"refreshes", device_->refreshes()},
        {"refresh_share", end_ps > 0 ? device_->refresh_ps() / end_ps : 0.0},
        {"row_hits", device_->row_hits()},
        {"row_misses", device_->row_misses()},
        {"row_conflicts", device_->row_conflicts()},
        {"row_hit_rate", all ? static_cast<double>(device_->row_hits()) / all : 0.0},
        {"page_policy", t.page_policy},
        {"address_mapping", t.address_mapping}};
    J ports = J::object();
    for (const auto& p : ports_) {
        J latency;
        latency["samples"] = p->transactions;
        if (p->transactions > 0) {
            latency["mean"] = p->latency_sum / static_cast<double>(p->transactions);
            for (const auto& [key, q] :
                 {std::pair<const char*, double>{"p50", 0.50}, {"p95", 0.95}, {"p99", 0.99}}) {
                const auto want = static_cast<double>(p->transactions) * q;
                double seen = 0;
                std::int64_t value = 1 << 14;  // in the overflow bin
                for (auto&& bin : bh::indexed(p->latency)) {
                    seen += *bin;
                    if (seen >= want) {
                        value = bin.bin();
                        break;
                    }
                }
                latency[key] = value;
            }
            latency["max"] = p->latency_max;
        }
        const std::uint64_t n = p->hits + p->misses + p->conflicts;
        const double bytes = static_cast<double>(p->bytes_read + p->bytes_written);
        ports[p->name] = {
            {"master", p->master},
            {"bytes_read", p->bytes_read},
            {"bytes_written", p->bytes_written},
            {"MBps", seconds > 0 ? bytes / seconds / 1e6 : 0.0},
            {"peak_MBps", cfg_.beat_bytes * pl_.mhz()},
            {"read_channel_utilisation",
             end_ps > 0 ? static_cast<double>(p->read_busy->total_ps()) / end_ps : 0.0},
            {"write_channel_utilisation",
             end_ps > 0 ? static_cast<double>(p->write_busy->total_ps()) / end_ps : 0.0},
            {"transactions", p->transactions},
            {"latency_cycles", latency},
            {"row_hit_rate", n ? static_cast<double>(p->hits) / n : 0.0}};
    }
    j["ports"] = ports;
    return j;
}

}  // namespace binofeat::model
