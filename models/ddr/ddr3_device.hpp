// A DDR3 device timing model behind an in-order, single-rank controller: plain C++, no SystemC.
// The timing comes from a data file (configs/ddr3/*.cfg), like DRAMSys' memspec; the checker
// keeps, per bank and for the whole device, the earliest tick each command may issue, so a
// command's time is one max() over a few numbers (DRAMSys' CheckerDDR3 in a few hundred lines).
//
// Semantics (each is asserted by tests/models/ddr/test_ddr3_device.cpp):
// - Time counts in tCK from 0. `ready_ps` is rounded up to the next tCK edge; results are
//   `tick * tck_ps`. A `ready_ps` smaller than the previous call's is treated as the previous.
// - Address decode, `row_bank_column`: log2(data_bytes) byte bits, then `column_bits` column bits
//   (the column counts data_bytes words), then log2(banks) bank bits, then `row_bits` row bits
//   (higher bits wrap). `bank_row_column`: column, row, then bank bits on top (higher bits wrap).
//   An access takes one BL8 column burst per aligned burst_bytes() chunk it touches (a partial
//   chunk is a masked burst / burst chop: the same command slot and BL/2 tCK of data bus).
//   A zero-length access takes no burst and returns ready (rounded) as both times.
// - Commands are issued in call order and, within a call, in burst order, one per tCK on one
//   command bus, never before the access's ready tick (an in-order controller without
//   look-ahead: the ACT for the next bank waits for the previous column command).
// - Per column burst: open row of its bank = hit (RD/WR); bank closed = miss (ACT, RD/WR); other
//   row open = conflict (PRE, ACT, RD/WR). The class is counted when its first command issues.
// - Constraints: ACT->RD/WR tRCD, ACT->PRE tRAS, ACT->ACT same bank tRC, PRE->ACT tRP,
//   ACT->ACT any bank tRRD, four ACTs per tFAW window, RD->RD and WR->WR tCCD,
//   RD->PRE tRTP, WR->PRE CWL + BL/2 + tWR, WR->RD CWL + BL/2 + tWTR, RD->WR CL + tCCD + 2 - CWL.
//   Read data runs [RD + CL, + BL/2), write data [WR + CWL, + BL/2); with tCCD >= BL/2 (checked
//   by the parser) the data bus never carries two bursts at once.
// - page_policy `close`: every column command auto-precharges (RDA/WRA), except that a burst
//   followed in the same access by a burst to the same bank and row keeps it open. The internal
//   precharge is at the bank's earliest legal PRE time and takes no command slot.
// - Refresh (all-bank): due at tREFI, 2 tREFI, ... Before issuing any command at or after the
//   pending due tick, the controller precharges every open bank (each PRE at the earliest tick
//   >= due that tRAS/tRTP/tWR and the command bus allow, earliest-ready bank first), issues REF at
//   max(due, every bank's PRE + tRP), and issues nothing until REF + tRFC. All banks are then
//   closed. Refreshes due while the device is idle happen at their due ticks; they are counted and
//   their tRFC accounted, and delay only a command that falls inside the last one's window. Long
//   idle spans are jumped in O(1).
// - data_busy_ps counts every scheduled burst's BL/2 tCK, including data that ends after a
//   later `until_ps` given to efficiency().
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace binofeat::model {

// The timing of one DDR3 rank; all timing in tCK except tck_ps. Defaults: the ZC706's PS DDR3,
// DDR3-1066F (7-7-7), 4 x MT41J256M8 = a 32-bit rank of 1 GB.
struct Ddr3Timing {
    std::string part;
    std::uint64_t tck_ps = 1875;
    int data_bytes = 4, banks = 8, row_bits = 15, column_bits = 10, burst_length = 8;
    int cl = 7, cwl = 6, trcd = 7, trp = 7, tras = 20, trc = 27, twr = 8, twtr = 4, trtp = 4,
        trrd = 4, tfaw = 20, trfc = 86, trefi = 4160, tccd = 4;
    std::string address_mapping = "row_bank_column";  // or "bank_row_column"
    std::string page_policy = "open";                 // or "close"

    std::uint64_t burst_bytes() const;  // data_bytes * burst_length
    std::uint64_t row_bytes() const;    // data_bytes << column_bits
    double peak_bytes_per_ps() const;   // two transfers of data_bytes per tCK
};

// Parses the text of a timing file ("key = value" lines, '#' comments). Every key must appear
// exactly once. Errors throw binofeat::ParamError with one line "origin:line: ... 'key' ...".
Ddr3Timing parse_ddr3_timing(const std::string& text, const std::string& origin);
// Reads and parses a timing file; ParamError if it cannot be read.
Ddr3Timing load_ddr3_timing(const std::string& path);

struct Ddr3Access {
    std::uint64_t first_data_ps = 0;                      // first data beat on the DRAM bus
    std::uint64_t data_end_ps = 0;                        // end of the last data beat
    int bursts = 0;                                       // BL8 column bursts it took
    int row_hits = 0, row_misses = 0, row_conflicts = 0;  // per burst: open row, closed, other row
    // Refreshes performed during this call, the idle ones before it included (64 bits: a call
    // after a day of idle time performs 1.1e10).
    std::uint64_t refreshes = 0;
};

// The device and its in-order controller. No allocation after construction; one access() costs
// O(bursts) plus O(banks) per refresh actually performed.
class Ddr3Device {
  public:
    // Throws binofeat::ParamError if `t` is out of range (the parser's checks).
    explicit Ddr3Device(const Ddr3Timing& t);

    // One access of `length` bytes at byte `address`, taken by the controller at `ready_ps`.
    Ddr3Access access(std::uint64_t address, unsigned length, bool write, std::uint64_t ready_ps);

    // Totals since construction.
    std::uint64_t refreshes() const { return refreshes_; }
    std::uint64_t refresh_ps() const;    // refreshes * tRFC * tCK
    std::uint64_t data_busy_ps() const;  // bursts * BL/2 tCK
    std::uint64_t row_hits() const { return hits_; }
    std::uint64_t row_misses() const { return misses_; }
    std::uint64_t row_conflicts() const { return conflicts_; }
    // Streaming efficiency over [0, until_ps]: data_busy_ps / until_ps (0 for until_ps 0).
    double efficiency(std::uint64_t until_ps) const;
    const Ddr3Timing& timing() const { return t_; }

  private:
    using Tick = std::int64_t;
    static constexpr int kMaxBanks = 16;
    struct Bank {
        std::int64_t open_row = -1;  // -1: precharged
        Tick act_ok = 0;             // earliest ACT (tRC, tRP)
        Tick col_ok = 0;             // earliest RD/WR (tRCD)
        Tick pre_ok = 0;             // earliest PRE (tRAS, tRTP, write recovery)
        Tick precharged = 0;         // last precharge + tRP: idle from here (REF may follow)
    };
    enum class Cmd { kPre, kAct, kCol };

    Tick earliest(Cmd c, const Bank& b, bool write) const;
    void issue(Cmd c, Bank& b, std::int64_t row, bool write, Tick at);
    void refresh();                   // the refresh of pending_due_
    void catch_up(Tick lower_bound);  // every refresh due at or before lower_bound

    Ddr3Timing t_;
    int byte_bits_ = 0, bank_bits_ = 0, burst_bits_ = 0;
    std::uint64_t col_mask_ = 0, bank_mask_ = 0, row_mask_ = 0;
    bool row_bank_column_ = true, close_page_ = false;
    Tick half_burst_ = 4;

    std::array<Bank, kMaxBanks> bank_{};
    std::array<Tick, 4> faw_{};  // last four ACT ticks, ring
    int faw_next_ = 0;
    Tick last_cmd_ = -1, last_act_, last_rd_, last_wr_;
    Tick ready_ = 0;        // latest ready tick seen
    Tick pending_due_ = 0;  // the next refresh due
    Tick refresh_end_ = 0;  // last REF + tRFC
    Tick data_end_ = 0;     // end of the last data burst (invariant check)
    std::uint64_t refreshes_ = 0, bursts_ = 0, hits_ = 0, misses_ = 0, conflicts_ = 0;
};

}  // namespace binofeat::model
