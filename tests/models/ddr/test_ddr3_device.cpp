// Tests of the DDR3 device timing model (models/ddr/ddr3_device.hpp) and its timing file, every
// expected time computed by hand from the ZC706 timing (DDR3-1066F: tCK 1875 ps, CL 7, CWL 6,
// tRCD 7, tRP 7, tRAS 20, tRC 27, tWR 8, tWTR 4, tRTP 4, tRRD 4, tFAW 20, tRFC 86, tREFI 4160,
// tCCD 4, BL8 = 4 tCK of data). Times in the comments are in tCK; "x ps" is x * 1875.
// Address map (row_bank_column, 4-byte beats): bits 0-1 byte, 2-11 column, 12-14 bank, 15-29 row:
// a 4 KB page per bank, bank = (addr >> 12) & 7, row = addr >> 15; one burst = 32 bytes.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "ddr/ddr3_device.hpp"
#include "io/params.hpp"

namespace binofeat::model {
namespace {

constexpr std::uint64_t kTck = 1875;
constexpr std::uint64_t ps(std::uint64_t tick) {
    return tick * kTck;
}

// A complete timing text, one key per line in this order (line numbers are known: line 1 is
// part, line 9 cl, line 21 tccd, ...).
std::vector<std::string> good_lines() {
    return {"part = test",       "tck_ps = 1875",
            "data_bytes = 4",    "banks = 8",
            "row_bits = 15",     "column_bits = 10",
            "burst_length = 8",  "cl = 7",
            "cwl = 6",           "trcd = 7",
            "trp = 7",           "tras = 20",
            "trc = 27",          "twr = 8",
            "twtr = 4",          "trtp = 4",
            "trrd = 4",          "tfaw = 20",
            "trfc = 86",         "trefi = 4160",
            "tccd = 4",          "address_mapping = row_bank_column",
            "page_policy = open"};
}

std::string join(const std::vector<std::string>& lines) {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
}

// The ParamError message of parsing `text` as "t.cfg" (empty if it parsed).
std::string parse_error(const std::string& text) {
    try {
        parse_ddr3_timing(text, "t.cfg");
    } catch (const ParamError& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

TEST(Ddr3Timing, ShippedFileParsesToTheZc706Values) {
    const Ddr3Timing t =
        load_ddr3_timing(BINOFEAT_SOURCE_DIR "/configs/ddr3/zc706_ddr3_1066_x32.cfg");
    EXPECT_EQ(t.part, "MT41J256M8-187E x4");
    EXPECT_EQ(t.tck_ps, 1875u);
    EXPECT_EQ(t.data_bytes, 4);
    EXPECT_EQ(t.banks, 8);
    EXPECT_EQ(t.row_bits, 15);
    EXPECT_EQ(t.column_bits, 10);
    EXPECT_EQ(t.burst_length, 8);
    EXPECT_EQ(t.cl, 7);
    EXPECT_EQ(t.cwl, 6);
    EXPECT_EQ(t.trcd, 7);
    EXPECT_EQ(t.trp, 7);
    EXPECT_EQ(t.tras, 20);
    EXPECT_EQ(t.trc, 27);
    EXPECT_EQ(t.twr, 8);
    EXPECT_EQ(t.twtr, 4);
    EXPECT_EQ(t.trtp, 4);
    EXPECT_EQ(t.trrd, 4);
    EXPECT_EQ(t.tfaw, 20);
    EXPECT_EQ(t.trfc, 86);
    EXPECT_EQ(t.trefi, 4160);
    EXPECT_EQ(t.tccd, 4);
    EXPECT_EQ(t.address_mapping, "row_bank_column");
    EXPECT_EQ(t.page_policy, "open");
    // 4 bytes x BL8 = 32; 4 bytes << 10 columns = 4096; 2 x 4 bytes per 1875 ps.
    EXPECT_EQ(t.burst_bytes(), 32u);
    EXPECT_EQ(t.row_bytes(), 4096u);
    EXPECT_DOUBLE_EQ(t.peak_bytes_per_ps(), 8.0 / 1875.0);
}

TEST(Ddr3Timing, GoodTextParsesAndUnreadableFileFails) {
    EXPECT_EQ(parse_error(join(good_lines())), "");
    EXPECT_THROW(load_ddr3_timing("/nonexistent/ddr3.cfg"), ParamError);
}

TEST(Ddr3Timing, UnknownKeyNamesFileLineAndKey) {
    auto lines = good_lines();
    lines.push_back("tfoo = 3");  // line 24
    const std::string e = parse_error(join(lines));
    EXPECT_TRUE(contains(e, "t.cfg:24:")) << e;
    EXPECT_TRUE(contains(e, "'tfoo'")) << e;
}

TEST(Ddr3Timing, MissingKeyNamesFileAndKey) {
    auto lines = good_lines();
    lines.erase(lines.begin() + 18);  // "trfc = 86"; 22 lines remain
    const std::string e = parse_error(join(lines));
    EXPECT_TRUE(contains(e, "t.cfg:22:")) << e;
    EXPECT_TRUE(contains(e, "missing key 'trfc'")) << e;
}

TEST(Ddr3Timing, DuplicateKeyNamesBothLines) {
    auto lines = good_lines();
    lines.push_back("# a comment");
    lines.push_back("cl = 8");  // line 25; the first cl is line 8
    const std::string e = parse_error(join(lines));
    EXPECT_TRUE(contains(e, "t.cfg:25:")) << e;
    EXPECT_TRUE(contains(e, "duplicate key 'cl'")) << e;
    EXPECT_TRUE(contains(e, "line 8")) << e;
}

TEST(Ddr3Timing, BadNumberNamesFileLineAndKey) {
    for (const char* bad : {"trcd = 7.5", "trcd = seven", "trcd =", "trcd = 7 # ok"}) {
        auto lines = good_lines();
        lines[9] = bad;  // line 10
        const std::string e = parse_error(join(lines));
        if (std::string(bad) == "trcd = 7 # ok") {
            EXPECT_EQ(e, "") << "a trailing comment is allowed";
            continue;
        }
        EXPECT_TRUE(contains(e, "t.cfg:10:")) << bad << ": " << e;
        EXPECT_TRUE(contains(e, "'trcd'")) << bad << ": " << e;
    }
}

TEST(Ddr3Timing, OutOfRangeValuesAreRejected) {
    struct Case {
        int line;
        const char* text;
        const char* key;
    };
    for (const Case& c :
         {Case{2, "tck_ps = 0", "'tck_ps'"}, Case{4, "banks = 6", "'banks'"},
          Case{4, "banks = 32", "'banks'"}, Case{3, "data_bytes = 3", "'data_bytes'"},
          Case{19, "trfc = 5000", "'trfc'"},  // not below tREFI
          Case{21, "tccd = 2", "'tccd'"},     // below BL/2: bursts would overlap
          Case{22, "address_mapping = rbc", "'address_mapping'"},
          Case{23, "page_policy = shut", "'page_policy'"}}) {
        auto lines = good_lines();
        lines[static_cast<std::size_t>(c.line - 1)] = c.text;
        const std::string e = parse_error(join(lines));
        EXPECT_TRUE(contains(e, "t.cfg:" + std::to_string(c.line) + ":")) << c.text << ": " << e;
        EXPECT_TRUE(contains(e, c.key)) << c.text << ": " << e;
    }
    Ddr3Timing t;
    t.banks = 3;
    EXPECT_THROW(Ddr3Device{t}, ParamError);
}

TEST(Ddr3Device, RowMissOnIdleDevice) {
    Ddr3Device d{Ddr3Timing{}};
    // ACT at 0; RD at 0 + tRCD = 7; data 7 + CL = 14 .. 14 + 4 = 18.
    const Ddr3Access a = d.access(0, 32, false, 0);
    EXPECT_EQ(a.first_data_ps, ps(14));
    EXPECT_EQ(a.data_end_ps, ps(18));
    EXPECT_EQ(a.bursts, 1);
    EXPECT_EQ(a.row_misses, 1);
    EXPECT_EQ(a.row_hits + a.row_conflicts, 0);
    EXPECT_EQ(d.data_busy_ps(), ps(4));
}

TEST(Ddr3Device, RowHitBackToBack) {
    Ddr3Device d{Ddr3Timing{}};
    const Ddr3Access a = d.access(0, 32, false, 0);
    // Next 32 B, same row: RD at max(last command + 1 = 8, RD + tCCD = 7 + 4 = 11) = 11;
    // data 11 + 7 = 18 .. 22, right behind the first burst's 14 .. 18.
    const Ddr3Access b = d.access(32, 32, false, 0);
    EXPECT_EQ(b.first_data_ps, ps(18));
    EXPECT_EQ(b.data_end_ps, ps(22));
    EXPECT_EQ(b.first_data_ps, a.data_end_ps);
    EXPECT_EQ(b.row_hits, 1);
    EXPECT_EQ(d.row_hits(), 1u);
    EXPECT_EQ(d.row_misses(), 1u);
}

TEST(Ddr3Device, FourBurstRead) {
    Ddr3Device d{Ddr3Timing{}};
    // ACT 0, RD 7, 11, 15, 19 (tCCD 4): data 14 .. 19 + 7 + 4 = 30. The bus carries 4 x 4 = 16
    // of the 30 tCK: 53 % for one isolated 128-byte read (ACT + tRCD + CL = 14 tCK of lead-in).
    const Ddr3Access a = d.access(0, 128, false, 0);
    EXPECT_EQ(a.first_data_ps, ps(14));
    EXPECT_EQ(a.data_end_ps, ps(30));
    EXPECT_EQ(a.bursts, 4);
    EXPECT_EQ(a.row_misses, 1);
    EXPECT_EQ(a.row_hits, 3);
    EXPECT_NEAR(d.efficiency(a.data_end_ps), 16.0 / 30.0, 1e-12);
}

TEST(Ddr3Device, BurstCountFollowsAlignedChunks) {
    Ddr3Device d{Ddr3Timing{}};
    // 16 bytes at 8 lie in chunk 0: one masked burst, 4 tCK of bus (ACT 0, RD 7, data 14 .. 18).
    const Ddr3Access a = d.access(8, 16, false, 0);
    EXPECT_EQ(a.bursts, 1);
    EXPECT_EQ(a.data_end_ps, ps(18));
    // 16 bytes at 56 touch chunks 1 (48..63) and 2 (64..79): RD at 11 and 15, data 18 .. 26.
    const Ddr3Access b = d.access(56, 16, false, 0);
    EXPECT_EQ(b.bursts, 2);
    EXPECT_EQ(b.first_data_ps, ps(18));
    EXPECT_EQ(b.data_end_ps, ps(26));
    // Zero bytes: no burst, both times = ready.
    const Ddr3Access z = d.access(0, 0, false, ps(100));
    EXPECT_EQ(z.bursts, 0);
    EXPECT_EQ(z.first_data_ps, ps(100));
}

TEST(Ddr3Device, ReadyIsRoundedUpAndNeverGoesBack) {
    Ddr3Device d{Ddr3Timing{}};
    // ready 1 ps -> tick 1: ACT 1, RD 8, data 15 .. 19.
    const Ddr3Access a = d.access(0, 32, false, 1);
    EXPECT_EQ(a.first_data_ps, ps(15));
    // ready 1875 * 200 + 1 -> tick 201, hit: RD 201, data 208 .. 212.
    const Ddr3Access b = d.access(32, 32, false, ps(200) + 1);
    EXPECT_EQ(b.first_data_ps, ps(208));
    // ready 0 after 201 counts as 201: RD at max(201, 202, 201 + 4) = 205, data 212 .. 216.
    const Ddr3Access c = d.access(64, 32, false, 0);
    EXPECT_EQ(c.first_data_ps, ps(212));
}

TEST(Ddr3Device, RowConflictSameBank) {
    Ddr3Device d{Ddr3Timing{}};
    d.access(0, 32, false, 0);  // ACT bank 0 row 0 at 0, RD 7
    // 32768 = bank 0, row 1. PRE at max(8, ACT + tRAS = 20, RD + tRTP = 11) = 20;
    // ACT at max(PRE + tRP = 27, ACT + tRC = 27) = 27; RD at 27 + tRCD = 34; data 41 .. 45.
    const Ddr3Access a = d.access(32768, 32, false, 0);
    EXPECT_EQ(a.row_conflicts, 1);
    EXPECT_EQ(a.first_data_ps, ps(41));
    EXPECT_EQ(a.data_end_ps, ps(45));
}

TEST(Ddr3Device, WriteThenReadTurnaround) {
    Ddr3Device d{Ddr3Timing{}};
    // ACT 0, WR 7, write data 7 + CWL = 13 .. 17.
    const Ddr3Access w = d.access(0, 32, true, 0);
    EXPECT_EQ(w.first_data_ps, ps(13));
    EXPECT_EQ(w.data_end_ps, ps(17));
    // RD >= WR + CWL + BL/2 + tWTR = 7 + 6 + 4 + 4 = 21; read data 28 .. 32.
    const Ddr3Access r = d.access(32, 32, false, 0);
    EXPECT_EQ(r.first_data_ps, ps(28));
    EXPECT_EQ(r.data_end_ps, ps(32));
    EXPECT_GE(r.first_data_ps, w.data_end_ps);
}

TEST(Ddr3Device, ReadThenWriteTurnaround) {
    Ddr3Device d{Ddr3Timing{}};
    const Ddr3Access r = d.access(0, 32, false, 0);  // ACT 0, RD 7, data 14 .. 18
    // WR >= RD + CL + tCCD + 2 - CWL = 7 + 7 + 4 + 2 - 6 = 14; write data 20 .. 24 (2 tCK of
    // bus turnaround after the read data).
    const Ddr3Access w = d.access(32, 32, true, 0);
    EXPECT_EQ(w.first_data_ps, ps(20));
    EXPECT_EQ(w.data_end_ps, ps(24));
    EXPECT_EQ(w.first_data_ps - r.data_end_ps, ps(2));
}

TEST(Ddr3Device, FiveBanksInOrderDoNotHitTrrdOrTfaw) {
    Ddr3Device d{Ddr3Timing{}};
    // In order, each ACT waits for the previous RD (ACT + tRCD): ACTs at 0, 8, 16, 24, 32, RDs at
    // 7, 15, 23, 31, 39, data RD + 7 .. + 11. tRRD (4) and tFAW (20 for four) never bind.
    for (std::uint64_t bank = 0; bank < 5; ++bank) {
        const Ddr3Access a = d.access(bank * 4096, 32, false, 0);
        EXPECT_EQ(a.row_misses, 1);
        EXPECT_EQ(a.first_data_ps, ps(8 * bank + 14)) << bank;
    }
}

TEST(Ddr3Device, TrrdAndTfawWithFiveActivates) {
    Ddr3Timing t;
    t.trcd = 1;  // so that the ACTs can come back to back
    Ddr3Device d{t};
    // ACT0 0, RD0 1; ACT1 max(2, ACT0 + tRRD = 4) = 4, RD1 5; ACT2 8, RD2 9; ACT3 12, RD3 13;
    // ACT4 max(14, ACT3 + 4 = 16, ACT0 + tFAW = 20) = 20, RD4 21. Data RD + 7.
    const std::uint64_t rd[] = {1, 5, 9, 13, 21};
    std::uint64_t previous_end = 0;
    for (std::uint64_t bank = 0; bank < 5; ++bank) {
        const Ddr3Access a = d.access(bank * 4096, 32, false, 0);
        EXPECT_EQ(a.first_data_ps, ps(rd[bank] + 7)) << bank;
        EXPECT_GE(a.first_data_ps, previous_end);
        previous_end = a.data_end_ps;
    }
    // A sixth bank: ACT5 max(22, ACT4 + 4 = 24, ACT1 + 20 = 24) = 24, RD5 25, data 32 .. 36.
    EXPECT_EQ(d.access(5 * 4096, 32, false, 0).first_data_ps, ps(32));
}

TEST(Ddr3Device, RefreshInTheMiddleOfAnAccess) {
    Ddr3Device d{Ddr3Timing{}};
    // 128-byte read at ready 4150, the first refresh due at 4160.
    // ACT 4150, RD1 4157 (data 4164 .. 4168). RD2 would go at 4161 >= 4160: refresh first.
    // PRE bank 0 at max(due 4160, ACT + tRAS = 4170, RD + tRTP = 4161) = 4170;
    // REF at PRE + tRP = 4177, nothing until 4177 + tRFC = 4263.
    // Bank closed: ACT 4263 (a miss), RD2 4270, RD3 4274, RD4 4278; data ends 4278 + 11 = 4289.
    const Ddr3Access a = d.access(0, 128, false, ps(4150));
    EXPECT_EQ(a.first_data_ps, ps(4164));
    EXPECT_EQ(a.data_end_ps, ps(4289));
    EXPECT_EQ(a.bursts, 4);
    EXPECT_EQ(a.row_misses, 2);
    EXPECT_EQ(a.row_hits, 2);
    EXPECT_EQ(a.refreshes, 1u);
    EXPECT_EQ(d.refreshes(), 1u);
    EXPECT_EQ(d.refresh_ps(), ps(86));
    // The next access, a hit: RD at max(4279, 4278 + 4 = 4282) = 4282, data 4289 .. 4293.
    EXPECT_EQ(d.access(128, 32, false, 0).first_data_ps, ps(4289));
}

TEST(Ddr3Device, IdleFastForwardOutsideARefreshWindow) {
    Ddr3Device d{Ddr3Timing{}};
    d.access(0, 32, false, 0);  // leaves bank 0 open: the first refresh precharges it
    // 1 s = 10^12 ps -> ceil(10^12 / 1875) = 533333334 tick (1875 * 533333333 = 10^12 - 625).
    // Refreshes due at k * 4160 <= 533333334: k <= 128205 (4160 * 128205 = 533332800; the
    // remainder 534 >= tRFC, so the last window [533332800, 533332886) is long over).
    // Bank 0 was closed by the first refresh: a miss, ACT 533333334, RD + 7, data + 14 .. + 18.
    const auto start = std::chrono::steady_clock::now();
    const Ddr3Access a = d.access(0, 32, false, 1000000000000ull);
    EXPECT_EQ(a.refreshes, 128205u);
    EXPECT_EQ(a.row_misses, 1);
    EXPECT_EQ(a.first_data_ps, ps(533333334ull + 14));
    EXPECT_EQ(a.data_end_ps, ps(533333334ull + 18));
    EXPECT_EQ(d.refresh_ps(), 128205ull * 86 * 1875);
    // One day: 8.64e16 ps = 46080000000000 tick exactly; floor(/ 4160) = 11076923076
    // (remainder 3840). Looping per refresh would take minutes; the jump is O(1).
    const Ddr3Access day = d.access(0, 32, false, 86400ull * 1000000000000ull);
    EXPECT_EQ(day.refreshes, 11076923076ull - 128205ull);
    EXPECT_EQ(day.first_data_ps, ps(46080000000000ull + 14));
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(Ddr3Device, IdleFastForwardInsideARefreshWindow) {
    Ddr3Device d{Ddr3Timing{}};
    // Ready at tick 128205 * 4160 + 10 = 533332810 (ps 999999018750): the refresh due at
    // 533332800 (all banks closed, so REF exactly at its due) blocks until 533332886.
    // ACT 533332886, RD 533332893, data 533332900 .. 533332904.
    const Ddr3Access a = d.access(0, 32, false, ps(533332810ull));
    EXPECT_EQ(a.refreshes, 128205u);
    EXPECT_EQ(a.first_data_ps, ps(533332900ull));
    EXPECT_EQ(a.data_end_ps, ps(533332904ull));
}

TEST(Ddr3Device, ClosePagePolicy) {
    Ddr3Timing t;
    t.page_policy = "close";
    Ddr3Device d{t};
    // A 128-byte read keeps its row open across its own bursts: 1 miss, 3 hits, as open page
    // (ACT 0, RD 7, 11, 15, 19; data ends 30). Auto-precharge after RD 19 at max(ACT + tRAS = 20,
    // 19 + tRTP = 23) = 23; the bank may be activated again at 23 + tRP = 30.
    const Ddr3Access a = d.access(0, 128, false, 0);
    EXPECT_EQ(a.row_misses, 1);
    EXPECT_EQ(a.row_hits, 3);
    EXPECT_EQ(a.data_end_ps, ps(30));
    // The same row again: a miss. ACT at max(20, ACT + tRC = 27, 30) = 30, RD 37, data 44 .. 48
    // (open page would have hit: RD 23, data 30 .. 34).
    const Ddr3Access b = d.access(128, 32, false, 0);
    EXPECT_EQ(b.row_misses, 1);
    EXPECT_EQ(b.row_hits + b.row_conflicts, 0);
    EXPECT_EQ(b.first_data_ps, ps(44));
    // Another row of the same bank: still a miss, never a conflict. Auto-precharge of bank 0 at
    // max(30 + 20 = 50, 37 + 4 = 41) = 50, ACT at max(50 + 7, 30 + 27) = 57, RD 64, data 71.
    const Ddr3Access c = d.access(32768, 32, false, 0);
    EXPECT_EQ(c.row_misses, 1);
    EXPECT_EQ(c.first_data_ps, ps(71));
    EXPECT_EQ(d.row_conflicts(), 0u);
}

TEST(Ddr3Device, BankRowColumnMapping) {
    Ddr3Timing t;
    t.address_mapping = "bank_row_column";
    Ddr3Device d{t};
    // bank_row_column: bits 2-11 column, 12-26 row, 27-29 bank. 4096 is bank 0, row 1: after a
    // read of row 0 (ACT 0, RD 7) a conflict (PRE 20, ACT 27, RD 34, data 41).
    d.access(0, 32, false, 0);
    const Ddr3Access a = d.access(4096, 32, false, 0);
    EXPECT_EQ(a.row_conflicts, 1);
    EXPECT_EQ(a.first_data_ps, ps(41));
    // 1 << 27 is bank 1, row 0: a miss. ACT at max(35, ACT + tRRD = 31) = 35, RD 42, data 49.
    const Ddr3Access b = d.access(1ull << 27, 32, false, 0);
    EXPECT_EQ(b.row_misses, 1);
    EXPECT_EQ(b.first_data_ps, ps(49));
    // 1 GB wraps to bank 0, row 0... bank 0 holds row 1 now: a conflict again.
    EXPECT_EQ(d.access(1ull << 30, 32, false, 0).row_conflicts, 1);
}

TEST(Ddr3Device, RowBankColumnWrapsAboveTheRowBits) {
    Ddr3Device d{Ddr3Timing{}};
    d.access(0, 32, false, 0);
    // 1 << 30 is above bit 29 (the top row bit): bank 0, row 0 again, a hit.
    EXPECT_EQ(d.access(1ull << 30, 32, false, 0).row_hits, 1);
}

TEST(Ddr3Device, DataBusCarriesOneBurstAtATime) {
    Ddr3Device d{Ddr3Timing{}};
    std::uint32_t s = 12345;
    auto next = [&s] {
        s = s * 1664525u + 1013904223u;
        return s >> 8;
    };
    std::uint64_t ready = 0, previous_end = 0, bursts = 0;
    for (int i = 0; i < 200000; ++i) {
        ready += next() % 64 * kTck / 2;
        const std::uint64_t address = (next() % 4 == 0 ? next() : next() % 65536) * 8;
        const unsigned length = 8 * (1 + next() % 32);
        const Ddr3Access a = d.access(address, length, next() % 3 == 0, ready);
        ASSERT_GE(a.first_data_ps, previous_end) << i;
        ASSERT_GE(a.first_data_ps, ready) << i;
        ASSERT_GE(a.data_end_ps, a.first_data_ps + ps(4) * static_cast<std::uint64_t>(a.bursts));
        ASSERT_EQ(a.row_hits + a.row_misses + a.row_conflicts, a.bursts);
        previous_end = a.data_end_ps;
        bursts += static_cast<std::uint64_t>(a.bursts);
    }
    EXPECT_EQ(d.data_busy_ps(), bursts * ps(4));
    EXPECT_EQ(d.row_hits() + d.row_misses() + d.row_conflicts(), bursts);
    EXPECT_GT(d.refreshes(), 0u);
}

TEST(Ddr3Device, StreamingSequentialWrite) {
    Ddr3Device d{Ddr3Timing{}};
    // 1 MB written in 128-byte accesses, all ready at 0: 32768 bursts, 131072 tCK of data.
    // Pages of 4 KB (128 bursts, 512 tCK) go to banks 0, 1, ..., 7, 0, ... Within a page WR every
    // tCCD = 4 tCK, back to back on the bus. Page changes (last WR at L):
    //   bank closed (miss):     ACT L+1, WR L+8            -> 4 tCK lost
    //   bank on an older row:   PRE L+1, ACT L+8, WR L+15  -> 11 tCK lost
    // A refresh (one per 4160 tCK) lands mid-page after a WR at w: the 7 idle banks are precharged
    // from the due tick on, the busy bank at w + CWL + BL/2 + tWR = w + 18, REF at w + 25, ACT
    // w + 111, WR w + 118 -> 114 tCK lost; but all banks are closed after it, so the next 7 page
    // changes are misses (4) instead of conflicts (11): 49 tCK won back.
    // Without refresh: data ends at 13 + 131072 + 7 * 4 + 248 * 11 = 133841;
    // with 32 refreshes (dues up to 133120 < end): + 32 * 114 - 32 * 7 * 7 = 135921.
    // Efficiency 131072 / 135921 = 0.9643. (The model gives 135901: a refresh that falls on a
    // page change overlaps its bubble, and the last one has only 5 page changes after it.)
    // Without refresh 131072 / 133841 = 0.979: refresh costs ~1.5 %, near tRFC / tREFI = 2.1 %.
    Ddr3Access a;
    for (std::uint64_t address = 0; address < (1u << 20); address += 128) {
        a = d.access(address, 128, true, 0);
    }
    EXPECT_EQ(d.data_busy_ps(), ps(131072));
    EXPECT_EQ(d.refreshes(), 32u);
    const double efficiency = d.efficiency(a.data_end_ps);
    EXPECT_NEAR(efficiency, 0.9643, 0.01);
    EXPECT_NEAR(static_cast<double>(a.data_end_ps / kTck), 135921.0, 40.0);
}

TEST(Ddr3Device, StreamingSequentialWriteWithoutRefresh) {
    Ddr3Timing t;
    t.trefi = 1000000;  // no refresh due within the run
    Ddr3Device d{t};
    // As StreamingSequentialWrite, exactly: first WR at ACT + tRCD = 7, data from 13; 32768
    // bursts back to back = 131072 tCK; 7 page changes to closed banks (+4 each) and 248 to
    // banks holding the row 32 KB below (+11 each): 13 + 131072 + 28 + 2728 = 133841.
    Ddr3Access a;
    for (std::uint64_t address = 0; address < (1u << 20); address += 128) {
        a = d.access(address, 128, true, 0);
    }
    EXPECT_EQ(a.data_end_ps, ps(133841));
    EXPECT_EQ(d.row_misses(), 8u);
    EXPECT_EQ(d.row_conflicts(), 248u);
    EXPECT_EQ(d.row_hits(), 32768u - 256u);
    EXPECT_NEAR(d.efficiency(a.data_end_ps), 131072.0 / 133841.0, 1e-12);
}

TEST(Ddr3Device, StreamingTwoWritersAndOneReader) {
    Ddr3Device d{Ddr3Timing{}};
    // The SoC's traffic: two cameras write 640x480 frames, the rectifier reads one, 128-byte
    // bursts in turn, all ready at 0. Frames at 0 (left), 614400 (right; 150 pages: bank
    // offset 6) and 307200 (read; 75 pages: bank offset 3): the three streams always use
    // three different banks and change page together every 32 rounds.
    // A round in steady state (all hits): W_A at t, t+4, t+8, t+12; W_B t+16 .. t+28;
    // RD >= WR + CWL + BL/2 + tWTR = t+28 + 14 = t+42, 46, 50, 54; next W_A >= RD + CL + tCCD + 2
    // - CWL = 54 + 7 = 61. 12 bursts = 48 tCK of data per 61: 78.7 %.
    // Page changes (every 32 rounds), each bank found open on another stream's older row:
    // W_A: PRE r+1, ACT r+8, WR r+15 instead of r+7 (+8); W_B: +11 (as the sequential case);
    // RD: PRE w+1, ACT w+8, RD w+15 instead of w+14 (+1): +20 per 32 rounds.
    // A refresh costs ~115 tCK (PREs up to the last WR + 18, tRP, tRFC, tRCD), and the page change
    // after it finds closed banks (+5 instead of +20). Per tREFI: 4160 tCK hold ~2.1 page
    // changes and one refresh: ~115 + 5 + 1.1 * 20 = ~142 tCK lost, the rest runs at 48/61:
    // efficiency ~ (4160 - 142) / 4160 * 48 / 61 = 0.760 (the model: 0.762; without refresh
    // 48 / (61 + 20 / 32) = 0.779, the model 0.779).
    const std::uint64_t frame = 640 * 480, left = 0, right = 2 * frame, rect = frame;
    Ddr3Access last;
    for (std::uint64_t offset = 0; offset + 128 <= frame; offset += 128) {
        d.access(left + offset, 128, true, 0);
        d.access(right + offset, 128, true, 0);
        last = d.access(rect + offset, 128, false, 0);
    }
    EXPECT_EQ(d.data_busy_ps(), ps(3 * frame / 32 * 4));
    EXPECT_NEAR(d.efficiency(last.data_end_ps), 0.760, 0.01);
}

}  // namespace
}  // namespace binofeat::model
