// A block's AXI-Lite register file as data: each register has an offset, a name, an access
// mode and a reset value; docs/registers.md mirrors the tables. A write can notify the block.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <systemc>
#include <tlm>
#include <vector>

namespace binofeat::model {

enum class Access { RW, RO, WO };

struct Register {
    std::uint32_t offset;
    std::string name;
    Access access;
    std::uint32_t reset;
    std::string help;
};

class RegisterFile {
  public:
    explicit RegisterFile(std::vector<Register> regs);
    std::uint32_t read(const std::string& name) const;
    void set(const std::string& name, std::uint32_t v);  // the block's own update (e.g. status)
    // Called after a bus write with (name, value).
    void on_write(std::function<void(const std::string&, std::uint32_t)> f) {
        on_write_ = std::move(f);
    }
    // Serves one 32-bit AXI-Lite access; sets the response status.
    void access(tlm::tlm_generic_payload& p);
    // The TLM target callback: an access takes `access_time` of the bus, and its effect (the
    // value read, the write and what it triggers) happens at the end of it, at the time the
    // caller's annotated delay plus the access time reach: the call waits for that.
    void b_transport(tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
        sc_core::wait(delay + access_time_);
        delay = sc_core::SC_ZERO_TIME;
        access(p);
    }
    void set_access_time(const sc_core::sc_time& t) { access_time_ = t; }
    const std::vector<Register>& table() const { return regs_; }

  private:
    std::vector<Register> regs_;
    std::vector<std::uint32_t> values_;
    std::function<void(const std::string&, std::uint32_t)> on_write_;
    sc_core::sc_time access_time_ = sc_core::SC_ZERO_TIME;
};

}  // namespace binofeat::model
