// A clock domain: cycles counted from time zero, resolved against the domain's period. Blocks
// keep their latencies in cycles and turn them into times only here.
#pragma once

#include <cstdint>
#include <systemc>

namespace binofeat::model {

// The time `ps` picoseconds from zero, as sc_time(ps, SC_PS) gives it, without that
// constructor's floating-point scaling where the two agree: the kernel's resolution is 1 ps
// (SystemC's default, which no program here changes) and the value is exact in a double.
inline sc_core::sc_time ps_time(std::uint64_t ps) {
    static const bool resolution_ps =
        sc_core::sc_get_time_resolution() == sc_core::sc_time(1.0, sc_core::SC_PS);
    if (resolution_ps && ps < (std::uint64_t{1} << 52)) return sc_core::sc_time::from_value(ps);
    return sc_core::sc_time(static_cast<double>(ps), sc_core::SC_PS);
}

// ps_time(ps).value().
inline std::uint64_t ps_value(std::uint64_t ps) {
    static const bool resolution_ps =
        sc_core::sc_get_time_resolution() == sc_core::sc_time(1.0, sc_core::SC_PS);
    if (resolution_ps && ps < (std::uint64_t{1} << 52)) return ps;
    return sc_core::sc_time(static_cast<double>(ps), sc_core::SC_PS).value();
}

class Clock {
  public:
    explicit Clock(double mhz = 100.0)
        : mhz_(mhz),
          period_(sc_core::sc_time(1e6 / mhz, sc_core::SC_PS)),
          exact_cycles_(period_.value() ? (std::uint64_t{1} << 52) / period_.value() : 0) {}
    double mhz() const { return mhz_; }
    const sc_core::sc_time& period() const { return period_; }
    // period * cycle; in integers where the double product (what sc_time's operator* computes,
    // rounded half up) is exact: below 2^52.
    sc_core::sc_time at(std::uint64_t cycle) const {
        if (cycle < exact_cycles_) return sc_core::sc_time::from_value(period_.value() * cycle);
        return period_ * static_cast<double>(cycle);
    }
    // at(cycle).value(): the time of the edge in the kernel's units.
    std::uint64_t value_at(std::uint64_t cycle) const {
        if (cycle < exact_cycles_) return period_.value() * cycle;
        return (period_ * static_cast<double>(cycle)).value();
    }
    // The first clock edge at or after `t`.
    std::uint64_t edge_at_or_after(const sc_core::sc_time& t) const {
        const std::uint64_t p = period_.value();
        return (t.value() + p - 1) / p;
    }
    std::uint64_t now_edge() const { return edge_at_or_after(sc_core::sc_time_stamp()); }
    // Waits (in an SC_THREAD) until the edge of `cycle`; returns immediately if already there.
    void wait_until(std::uint64_t cycle) const {
        const sc_core::sc_time t = at(cycle), now = sc_core::sc_time_stamp();
        if (t > now) sc_core::wait(t - now);
    }
    // Converts a time in another domain to this domain's cycles (rounded up to an edge).
    std::uint64_t cycles_of(const sc_core::sc_time& t) const { return edge_at_or_after(t); }

  private:
    double mhz_;
    sc_core::sc_time period_;
    std::uint64_t exact_cycles_;  // cycles below which period * cycle is exact in a double
};

}  // namespace binofeat::model
