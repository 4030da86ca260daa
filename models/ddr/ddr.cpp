#include "ddr/ddr.hpp"

#include <cstring>
#include <stdexcept>

#include "ddr/ddr3_memory.hpp"
#include "ddr/ideal_ddr.hpp"

namespace binofeat::model {

namespace {
// A kernel time in ps (the kernel's resolution is 1 ps in every program here; clock.hpp).
std::uint64_t picoseconds(const sc_core::sc_time& t) {
    static const bool resolution_ps =
        sc_core::sc_get_time_resolution() == sc_core::sc_time(1.0, sc_core::SC_PS);
    if (resolution_ps) return t.value();
    return static_cast<std::uint64_t>(t.to_seconds() * 1e12 + 0.5);
}
}  // namespace

AxiPort axi_port(const DdrConfig& cfg) {
    return {static_cast<unsigned>(cfg.beat_bytes), static_cast<unsigned>(cfg.burst_beats),
            static_cast<unsigned>(cfg.outstanding)};
}

std::unique_ptr<Ddr> make_ddr(sc_core::sc_module_name name, const Clock& pl, const DdrConfig& cfg,
                              const AddressMap& map, Stats& stats, Tracer& tracer) {
    if (cfg.model == "ddr3") return std::make_unique<Ddr3Memory>(name, pl, cfg, map, stats, tracer);
    if (cfg.model == "ideal") return std::make_unique<IdealDdr>(name, pl, cfg, map, stats, tracer);
    throw std::invalid_argument("ddr.model '" + cfg.model + "' is neither ddr3 nor ideal");
}

Ddr::Ddr(sc_core::sc_module_name name, const Clock& pl, const DdrConfig& cfg, const AddressMap& map,
         Stats& stats, Tracer& tracer)
    : sc_module(name),
      axi("axi"),
      pl_(pl),
      cfg_(cfg),
      stats_(stats),
      tracer_(tracer),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))) {
    axi.register_b_transport(this, &Ddr::b_transport);
    frames_.assign(map.frames_bytes(), 0);
    results_.assign(map.result_bytes, 0);
    luts_.assign(2 * map.lut_bytes, 0);
    reading_ = tracer.probe(basename(), "read_port", 4);
    writing_ = tracer.probe(basename(), "write_port", 4);
}

Ddr::~Ddr() = default;

void Ddr::add_port(const std::string& port, const std::string& master) {
    ports_.push_back({port, master});
    port_added(ports_.back());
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

// What every model takes: INCR bursts (streaming width = length) within one region, byte enables
// with a pattern; then the model's own AXI rules.
bool Ddr::check(tlm::tlm_generic_payload& p) const {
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
    if (!burst_allowed(p)) {
        p.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
        return false;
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

void Ddr::b_transport(int port, tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    if (!check(p)) return;
    const unsigned len = p.get_data_length();
    std::uint8_t* mem = locate(p.get_address(), len);
    if (mem == nullptr) {
        p.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    Burst burst;
    burst.port = port;
    if (const auto* a = p.get_extension<AxiAttributes>()) burst.id = a->id;
    burst.address = p.get_address();
    burst.arrival = pl_.edge_at_or_after(sc_core::sc_time_stamp() + delay);
    burst.length = len;
    burst.write = p.is_write();
    DdrTransaction observed;
    if (observer_ != nullptr) {
        observed = describe(burst, p, delay);
        observer_->requested(observed);
    }
    const std::uint64_t data_start = transact(burst, p, delay);
    move_data(p, mem);
    stats_.ddr_bytes(data_start, len);
    p.set_response_status(tlm::TLM_OK_RESPONSE);
    if (observer_ != nullptr) {
        const sc_core::sc_time response = sc_core::sc_time_stamp() + delay;
        observed.response_ps = picoseconds(response);
        observed.response_cycle = pl_.edge_at_or_after(response);
        observer_->responded(observed);
    }
}

DdrTransaction Ddr::describe(const Burst& burst, const tlm::tlm_generic_payload& p,
                             const sc_core::sc_time& delay) {
    DdrTransaction t;
    t.sequence = observed_++;
    t.time_ps = picoseconds(sc_core::sc_time_stamp() + delay);
    t.cycle = burst.arrival;
    t.delta = sc_core::sc_delta_count_at_current_time();
    if (static_cast<std::size_t>(burst.port) < ports_.size()) {  // declared with add_port
        const Port& port = ports_[static_cast<std::size_t>(burst.port)];
        t.port = port.name;
        t.master = port.master;
    }
    if (const auto* a = p.get_extension<AxiAttributes>()) {
        t.has_id = true;
        t.id = a->id;
    }
    t.write = burst.write;
    t.address = burst.address;
    t.bytes = burst.length;
    return t;
}

void Ddr::trace_data(const Burst& burst, const sc_core::sc_time& from, const sc_core::sc_time& to) {
    Probe& probe = burst.write ? writing_ : reading_;
    if (!probe) return;
    probe.set(static_cast<std::uint64_t>(burst.port) + 1, from);
    probe.set(0, to);
}

nlohmann::ordered_json Ddr::figures(const sc_core::sc_time& end) const {
    const std::uint64_t cycles = stats_.cycles(end);
    const std::uint64_t busy = stats_.cycles(activity_.total_ps());
    nlohmann::ordered_json j;
    j["model"] = cfg_.model;
    j["bytes_read"] = bytes_read_;
    j["bytes_written"] = bytes_written_;
    j["busy_cycles"] = busy;
    j["utilisation"] = cycles ? static_cast<double>(busy) / cycles : 0.0;
    add_figures(j, end);
    return j;
}

}  // namespace binofeat::model
