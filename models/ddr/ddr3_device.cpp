#include "ddr/ddr3_device.hpp"

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/params.hpp"

namespace binofeat::model {
namespace {

using Tick = std::int64_t;
constexpr Tick kNever = -(Tick{1} << 40);  // "no such command yet": far before tick 0

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

bool power_of_two(long long v) {
    return v > 0 && (v & (v - 1)) == 0;
}

int log2_exact(long long v) {
    int n = 0;
    while ((1LL << n) < v) ++n;
    return n;
}

// One integer key of the timing file: its field and its sane range.
struct IntKey {
    const char* name;
    int Ddr3Timing::*field;
    long long min, max;
    bool pow2;
};

constexpr IntKey kIntKeys[] = {
    {"data_bytes", &Ddr3Timing::data_bytes, 1, 16, true},
    {"banks", &Ddr3Timing::banks, 1, 16, true},
    {"row_bits", &Ddr3Timing::row_bits, 1, 20, false},
    {"column_bits", &Ddr3Timing::column_bits, 3, 14, false},
    {"burst_length", &Ddr3Timing::burst_length, 4, 8, true},
    {"cl", &Ddr3Timing::cl, 1, 64, false},
    {"cwl", &Ddr3Timing::cwl, 1, 64, false},
    {"trcd", &Ddr3Timing::trcd, 1, 64, false},
    {"trp", &Ddr3Timing::trp, 1, 64, false},
    {"tras", &Ddr3Timing::tras, 1, 128, false},
    {"trc", &Ddr3Timing::trc, 1, 192, false},
    {"twr", &Ddr3Timing::twr, 1, 64, false},
    {"twtr", &Ddr3Timing::twtr, 1, 64, false},
    {"trtp", &Ddr3Timing::trtp, 1, 64, false},
    {"trrd", &Ddr3Timing::trrd, 1, 64, false},
    {"tfaw", &Ddr3Timing::tfaw, 0, 256, false},
    {"trfc", &Ddr3Timing::trfc, 1, 4096, false},
    {"trefi", &Ddr3Timing::trefi, 1, 1000000, false},
    {"tccd", &Ddr3Timing::tccd, 1, 64, false},
};
constexpr int kIntKeyCount = static_cast<int>(sizeof kIntKeys / sizeof kIntKeys[0]);
// The other keys, after the integer ones in the "seen on line" table.
enum Extra { kPart = kIntKeyCount, kTck, kMapping, kPolicy, kKeyCount };
const char* const kExtraNames[] = {"part", "tck_ps", "address_mapping", "page_policy"};

const char* key_name(int k) {
    return k < kIntKeyCount ? kIntKeys[k].name : kExtraNames[k - kPart];
}

int find_key(const std::string& name) {
    for (int k = 0; k < kKeyCount; ++k) {
        if (name == key_name(k)) return k;
    }
    return -1;
}

// "origin:line: what" (line 0: a struct not read from a file, "origin: what").
[[noreturn]] void fail(const std::string& origin, int line, const std::string& what) {
    throw ParamError(origin + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                     what);
}

long long parse_integer(const std::string& origin, int line, const std::string& key,
                        const std::string& text) {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno != 0) {
        fail(origin, line, "key '" + key + "': '" + text + "' is not an integer");
    }
    return v;
}

// Range checks shared by the parser and the device's constructor; `line_of[k]` is the line of
// key k (0 when not from a file).
void validate(const Ddr3Timing& t, const std::string& origin, const int* line_of) {
    auto bad = [&](int k, const std::string& why) {
        fail(origin, line_of[k], "key '" + std::string(key_name(k)) + "' " + why);
    };
    for (int k = 0; k < kIntKeyCount; ++k) {
        const IntKey& key = kIntKeys[k];
        const long long v = t.*key.field;
        if (v < key.min || v > key.max || (key.pow2 && !power_of_two(v))) {
            bad(k, "= " + std::to_string(v) + " is out of range [" + std::to_string(key.min) +
                       ", " + std::to_string(key.max) + "]" + (key.pow2 ? ", a power of two" : ""));
        }
    }
    if (t.tck_ps < 1 || t.tck_ps > 100000) {
        bad(kTck, "= " + std::to_string(t.tck_ps) + " is out of range [1, 100000]");
    }
    if (t.address_mapping != "row_bank_column" && t.address_mapping != "bank_row_column") {
        bad(kMapping,
            "must be row_bank_column or bank_row_column, got '" + t.address_mapping + "'");
    }
    if (t.page_policy != "open" && t.page_policy != "close") {
        bad(kPolicy, "must be open or close, got '" + t.page_policy + "'");
    }
    const int k_tccd = find_key("tccd"), k_trfc = find_key("trfc"), k_col = find_key("column_bits");
    if (2 * t.tccd < t.burst_length) bad(k_tccd, "must be at least burst_length / 2");
    if (t.trfc >= t.trefi) bad(k_trfc, "must be less than trefi");
    if ((1 << t.column_bits) < t.burst_length) bad(k_col, "leaves fewer columns than a burst");
    if (log2_exact(t.data_bytes) + t.column_bits + log2_exact(t.banks) + t.row_bits > 40) {
        bad(find_key("row_bits"), "makes the address wider than 40 bits");
    }
}

}  // namespace

std::uint64_t Ddr3Timing::burst_bytes() const {
    return static_cast<std::uint64_t>(data_bytes) * static_cast<std::uint64_t>(burst_length);
}

std::uint64_t Ddr3Timing::row_bytes() const {
    return static_cast<std::uint64_t>(data_bytes) << column_bits;
}

double Ddr3Timing::peak_bytes_per_ps() const {
    return 2.0 * data_bytes / static_cast<double>(tck_ps);
}

Ddr3Timing parse_ddr3_timing(const std::string& text, const std::string& origin) {
    Ddr3Timing t;
    int line_of[kKeyCount] = {};
    std::istringstream in(text);
    std::string raw;
    int number = 0;
    while (std::getline(in, raw)) {
        ++number;
        const auto hash = raw.find('#');
        if (hash != std::string::npos) raw.resize(hash);
        const std::string line = trim(raw);
        if (line.empty()) continue;
        const auto eq = line.find('=');
        if (eq == std::string::npos)
            fail(origin, number, "expected 'key = value', got '" + line + "'");
        const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
        const int k = find_key(key);
        if (k < 0) fail(origin, number, "unknown key '" + key + "'");
        if (line_of[k] != 0) {
            fail(origin, number,
                 "duplicate key '" + key + "' (first on line " + std::to_string(line_of[k]) + ")");
        }
        line_of[k] = number;
        if (k < kIntKeyCount) {
            const long long v = parse_integer(origin, number, key, value);
            // Out-of-int values are clamped into a value validate() rejects with the same key.
            t.*kIntKeys[k].field = static_cast<int>(std::clamp(v, -1LL, 1LL << 30));
        } else if (k == kTck) {
            const long long v = parse_integer(origin, number, key, value);
            t.tck_ps = static_cast<std::uint64_t>(std::clamp(v, 0LL, 1LL << 40));
        } else if (k == kPart) {
            if (value.empty()) fail(origin, number, "key 'part' needs a value");
            t.part = value;
        } else if (k == kMapping) {
            t.address_mapping = value;
        } else {
            t.page_policy = value;
        }
    }
    for (int k = 0; k < kKeyCount; ++k) {
        if (line_of[k] == 0) {
            fail(origin, number, "missing key '" + std::string(key_name(k)) + "' (end of file)");
        }
    }
    validate(t, origin, line_of);
    return t;
}

Ddr3Timing load_ddr3_timing(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw ParamError("cannot read DDR3 timing file '" + path + "'");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_ddr3_timing(text.str(), path);
}

Ddr3Device::Ddr3Device(const Ddr3Timing& t) : t_(t) {
    const int no_lines[kKeyCount] = {};
    validate(t_, "Ddr3Timing", no_lines);
    byte_bits_ = log2_exact(t_.data_bytes);
    burst_bits_ = log2_exact(static_cast<long long>(t_.burst_bytes()));
    bank_bits_ = log2_exact(t_.banks);
    col_mask_ = (std::uint64_t{1} << t_.column_bits) - 1;
    bank_mask_ = static_cast<std::uint64_t>(t_.banks) - 1;
    row_mask_ = (std::uint64_t{1} << t_.row_bits) - 1;
    row_bank_column_ = t_.address_mapping == "row_bank_column";
    close_page_ = t_.page_policy == "close";
    half_burst_ = t_.burst_length / 2;
    faw_.fill(kNever);
    last_act_ = last_rd_ = last_wr_ = kNever;
    pending_due_ = t_.trefi;
}

std::uint64_t Ddr3Device::refresh_ps() const {
    return refreshes_ * static_cast<std::uint64_t>(t_.trfc) * t_.tck_ps;
}

std::uint64_t Ddr3Device::data_busy_ps() const {
    return bursts_ * static_cast<std::uint64_t>(half_burst_) * t_.tck_ps;
}

double Ddr3Device::efficiency(std::uint64_t until_ps) const {
    return until_ps == 0 ? 0.0
                         : static_cast<double>(data_busy_ps()) / static_cast<double>(until_ps);
}

// The earliest tick command `c` may issue to bank `b` (ready tick, command bus and refresh
// included); one max() over the checker's numbers. Inlined into access(), which calls it for
// every command.
[[gnu::always_inline]] inline Ddr3Device::Tick Ddr3Device::earliest(Cmd c, const Bank& b,
                                                                    bool write) const {
    Tick at = std::max({ready_, last_cmd_ + 1, refresh_end_});
    switch (c) {
        case Cmd::kPre:
            return std::max(at, b.pre_ok);
        case Cmd::kAct:
            return std::max({at, b.act_ok, last_act_ + t_.trrd, faw_[faw_next_] + t_.tfaw});
        case Cmd::kCol:
            if (write) {
                return std::max(
                    {at, b.col_ok, last_wr_ + t_.tccd, last_rd_ + t_.cl + t_.tccd + 2 - t_.cwl});
            }
            return std::max(
                {at, b.col_ok, last_rd_ + t_.tccd, last_wr_ + t_.cwl + half_burst_ + t_.twtr});
    }
    return at;
}

[[gnu::always_inline]] inline void Ddr3Device::issue(Cmd c, Bank& b, std::int64_t row, bool write,
                                                     Tick at) {
    last_cmd_ = at;
    switch (c) {
        case Cmd::kPre:
            b.open_row = -1;
            b.precharged = at + t_.trp;
            b.act_ok = std::max(b.act_ok, b.precharged);
            break;
        case Cmd::kAct:
            b.open_row = row;
            b.act_ok = at + t_.trc;
            b.col_ok = at + t_.trcd;
            b.pre_ok = std::max(b.pre_ok, at + t_.tras);
            last_act_ = at;
            faw_[faw_next_] = at;
            faw_next_ = (faw_next_ + 1) % 4;
            break;
        case Cmd::kCol: {
            const Tick data = at + (write ? t_.cwl : t_.cl);
            assert(data >= data_end_);  // one burst at a time on the data bus
            data_end_ = data + half_burst_;
            if (write) {
                last_wr_ = at;
                b.pre_ok = std::max(b.pre_ok, at + t_.cwl + half_burst_ + t_.twr);
            } else {
                last_rd_ = at;
                b.pre_ok = std::max(b.pre_ok, at + t_.trtp);
            }
            ++bursts_;
            break;
        }
    }
}

void Ddr3Device::refresh() {
    const Tick due = pending_due_;
    for (;;) {  // precharge the open banks, the earliest-ready first
        Bank* next = nullptr;
        for (int i = 0; i < t_.banks; ++i) {
            Bank& b = bank_[static_cast<std::size_t>(i)];
            if (b.open_row >= 0 && (next == nullptr || b.pre_ok < next->pre_ok)) next = &b;
        }
        if (next == nullptr) break;
        issue(Cmd::kPre, *next, -1, false,
              std::max({due, last_cmd_ + 1, refresh_end_, next->pre_ok}));
    }
    Tick ref = std::max({due, last_cmd_ + 1, refresh_end_});
    for (int i = 0; i < t_.banks; ++i) {
        ref = std::max(ref, bank_[static_cast<std::size_t>(i)].precharged);
    }
    last_cmd_ = ref;
    refresh_end_ = ref + t_.trfc;
    pending_due_ += t_.trefi;
    ++refreshes_;
}

void Ddr3Device::catch_up(Tick lower_bound) {
    while (pending_due_ <= lower_bound) {
        refresh();
        // Every bank is closed now; once the last window ends before the next due, each further
        // refresh up to lower_bound issues exactly at its due tick (tRFC < tREFI): jump them.
        if (pending_due_ <= lower_bound && refresh_end_ <= pending_due_) {
            const Tick n = (lower_bound - pending_due_) / t_.trefi + 1;
            const Tick last = pending_due_ + (n - 1) * t_.trefi;
            last_cmd_ = last;
            refresh_end_ = last + t_.trfc;
            pending_due_ += n * t_.trefi;
            refreshes_ += static_cast<std::uint64_t>(n);
        }
    }
}

Ddr3Access Ddr3Device::access(std::uint64_t address, unsigned length, bool write,
                              std::uint64_t ready_ps) {
    const auto tck = t_.tck_ps;
    const Tick ready = static_cast<Tick>((ready_ps + tck - 1) / tck);
    ready_ = std::max(ready_, ready);
    Ddr3Access r;
    const std::uint64_t refreshes_before = refreshes_;
    catch_up(std::max(ready_, last_cmd_ + 1));
    if (length == 0) {
        r.refreshes = refreshes_ - refreshes_before;
        r.first_data_ps = r.data_end_ps = static_cast<std::uint64_t>(ready_) * tck;
        return r;
    }
    const std::uint64_t bb = t_.burst_bytes();
    // bb is a power of two (data_bytes and burst_length are): shifts, not divisions.
    const std::uint64_t first = address >> burst_bits_,
                        last = (address + length - 1) >> burst_bits_;
    const int col_bits = t_.column_bits, row_bits = t_.row_bits;
    auto decode = [&](std::uint64_t chunk, std::uint64_t& bank, std::int64_t& row) {
        const std::uint64_t word = chunk * bb >> byte_bits_;
        if (row_bank_column_) {
            bank = word >> col_bits & bank_mask_;
            row = static_cast<std::int64_t>(word >> (col_bits + bank_bits_) & row_mask_);
        } else {
            row = static_cast<std::int64_t>(word >> col_bits & row_mask_);
            bank = word >> (col_bits + row_bits) & bank_mask_;
        }
    };
    std::uint64_t bank_index = 0;
    std::int64_t row = 0;
    decode(first, bank_index, row);
    for (std::uint64_t chunk = first; chunk <= last; ++chunk) {
        Bank& b = bank_[bank_index];
        bool counted = false;
        for (;;) {
            const Cmd c = b.open_row == row ? Cmd::kCol : b.open_row < 0 ? Cmd::kAct : Cmd::kPre;
            const Tick at = earliest(c, b, write);
            if (at >= pending_due_) {
                refresh();
                continue;
            }
            if (!counted) {
                counted = true;
                if (c == Cmd::kCol) {
                    ++r.row_hits;
                } else if (c == Cmd::kAct) {
                    ++r.row_misses;
                } else {
                    ++r.row_conflicts;
                }
            }
            issue(c, b, row, write, at);
            if (c != Cmd::kCol) continue;
            const Tick data = at + (write ? t_.cwl : t_.cl);
            if (r.bursts == 0) r.first_data_ps = static_cast<std::uint64_t>(data) * tck;
            r.data_end_ps = static_cast<std::uint64_t>(data + half_burst_) * tck;
            ++r.bursts;
            break;
        }
        std::uint64_t next_bank = bank_index;
        std::int64_t next_row = row;
        if (chunk < last) decode(chunk + 1, next_bank, next_row);
        if (close_page_ && (chunk == last || next_bank != bank_index || next_row != row)) {
            b.open_row = -1;  // auto-precharge at the earliest legal PRE tick
            b.precharged = b.pre_ok + t_.trp;
            b.act_ok = std::max(b.act_ok, b.precharged);
        }
        bank_index = next_bank;
        row = next_row;
    }
    hits_ += static_cast<std::uint64_t>(r.row_hits);
    misses_ += static_cast<std::uint64_t>(r.row_misses);
    conflicts_ += static_cast<std::uint64_t>(r.row_conflicts);
    r.refreshes = refreshes_ - refreshes_before;
    return r;
}

}  // namespace binofeat::model
