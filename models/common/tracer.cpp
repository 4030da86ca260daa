#include "tracer.hpp"

#include <algorithm>
#include <cerrno>
#include <map>
#include <stdexcept>

#include "io/io.hpp"

namespace binofeat::model {

void Tracer::enable_blocks(std::vector<std::string> blocks) {
    enabled_ = true;
    blocks_ = std::move(blocks);
}

void Tracer::enable(std::vector<std::string> blocks, Window window) {
    enable_blocks(std::move(blocks));
    lo_ = floor_ = window.start.value();
    hi_ = window.end == sc_core::sc_max_time() ? kNever : window.end.value();
}

void Tracer::enable_frames(std::vector<std::string> blocks, int first, int last) {
    enable_blocks(std::move(blocks));
    first_frame_ = first;
    last_frame_ = last;
    lo_ = hi_ = kNever;
    floor_ = 0;
}

bool Tracer::selected(const std::string& block) const {
    if (!enabled_) return false;
    if (blocks_.empty()) return true;
    for (const auto& b : blocks_) {
        if (block == b || block.rfind(b + ".", 0) == 0) return true;
    }
    return false;
}

Probe Tracer::probe(const std::string& block, const std::string& name, int width) {
    seen_.insert(block);
    Probe p;
    if (!selected(block)) return p;
    p.tracer_ = this;
    p.id_ = static_cast<int>(signals_.size());
    signals_.push_back({block, name, width});
    initial_.push_back({});  // every signal starts at 0
    return p;
}

std::string Tracer::unknown_blocks() const {
    std::string unknown, all;
    for (const auto& b : blocks_) {
        bool found = false;
        for (const auto& s : seen_) found = found || s == b || s.rfind(b + ".", 0) == 0;
        if (!found) unknown += (unknown.empty() ? "'" : ", '") + b + "'";
    }
    if (unknown.empty()) return "";
    for (const auto& s : seen_)
        if (s.find('.') == std::string::npos) all += (all.empty() ? "" : ", ") + s;
    return "no block " + unknown + " (blocks: " + all + ")";
}

// A change before the window: the latest one (by time, then by arrival) is the signal's value
// when the window starts.
void Tracer::fold(const Change& c) {
    Initial& i = initial_[static_cast<std::size_t>(c.id)];
    if (c.time_ps >= i.time_ps) i = {c.time_ps, c.value};
}

void Tracer::fold_below(std::uint64_t t) {
    auto keep = std::stable_partition(pending_.begin(), pending_.end(),
                                      [t](const Change& c) { return c.time_ps >= t; });
    for (auto it = keep; it != pending_.end(); ++it) fold(*it);
    pending_.erase(keep, pending_.end());
}

void Tracer::record(int id, std::uint64_t value, const sc_core::sc_time& t) {
    const Change c{t.value(), id, value};
    if (hi_ != kNever && c.time_ps > hi_) return;
    if (!dumped_ && c.time_ps < floor_) {
        fold(c);
        return;
    }
    if (c.time_ps < written_to_) {
        ++figures_.late_changes;
        return;
    }
    pending_.push_back(c);
    figures_.peak_buffered = std::max(figures_.peak_buffered, pending_.size());
}

namespace {
std::string vcd_id(int n) {
    std::string s;
    do {
        s += static_cast<char>('!' + n % 94);
        n /= 94;
    } while (n > 0);
    return s;
}
}  // namespace

void Tracer::open(const std::string& path, const std::string& shown) {
    path_ = shown.empty() ? path : shown;
    out_.open(path, std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error(write_error(path_, errno ? errno : EIO));
    out_ << "$date simulated $end\n$version binofeat-sim $end\n$timescale 1ps $end\n";
    // Scopes: block names split at '.'.
    std::map<std::string, std::vector<int>> by_block;
    for (std::size_t i = 0; i < signals_.size(); ++i)
        by_block[signals_[i].block].push_back(static_cast<int>(i));
    out_ << "$scope module soc $end\n";
    for (const auto& [block, ids] : by_block) {
        int depth = 0;
        std::size_t start = 0;
        while (true) {
            const auto dot = block.find('.', start);
            out_ << "$scope module " << block.substr(start, dot - start) << " $end\n";
            ++depth;
            if (dot == std::string::npos) break;
            start = dot + 1;
        }
        for (int id : ids) {
            out_ << "$var wire " << signals_[id].width << ' ' << vcd_id(id) << ' '
                 << signals_[id].name << " $end\n";
        }
        for (int d = 0; d < depth; ++d) out_ << "$upscope $end\n";
    }
    out_ << "$upscope $end\n$enddefinitions $end\n";
    current_.assign(signals_.size(), kNever);
}

void Tracer::write_change(const Change& c) {
    if (current_[static_cast<std::size_t>(c.id)] == c.value) return;
    current_[static_cast<std::size_t>(c.id)] = c.value;
    if (c.time_ps != last_time_) {
        out_ << '#' << c.time_ps << '\n';
        last_time_ = c.time_ps;
    }
    const int w = signals_[static_cast<std::size_t>(c.id)].width;
    if (w == 1) {
        out_ << (c.value & 1) << vcd_id(c.id) << '\n';
    } else {
        out_ << 'b';
        bool leading = true;
        for (int b = w - 1; b >= 0; --b) {
            const bool bit = (c.value >> b) & 1;
            if (bit) leading = false;
            if (!leading || b == 0) out_ << (bit ? '1' : '0');
        }
        out_ << ' ' << vcd_id(c.id) << '\n';
    }
    ++figures_.changes_written;
}

// The window's first time stamp with every signal's value at that moment.
void Tracer::write_header() {
    out_ << '#' << lo_ << "\n$dumpvars\n";
    last_time_ = lo_;
    for (std::size_t id = 0; id < signals_.size(); ++id)
        write_change({lo_, static_cast<int>(id), initial_[id].value});
    figures_.changes_written = 0;  // the initial values are not changes
    out_ << "$end\n";
    dumped_ = true;
}

void Tracer::advance(std::uint64_t horizon) {
    if (!out_.is_open() || horizon <= written_to_) return;
    if (!dumped_) {
        if (floor_ > folded_) {  // only when the floor has risen: the rest is above it
            fold_below(floor_);
            folded_ = floor_;
        }
        // The initial values are final once nothing earlier than the window can arrive.
        if (lo_ == kNever || horizon <= lo_) return;
        write_header();
    }
    auto later = std::stable_partition(pending_.begin(), pending_.end(),
                                       [horizon](const Change& c) { return c.time_ps < horizon; });
    std::stable_sort(pending_.begin(), later,
                     [](const Change& a, const Change& b) { return a.time_ps < b.time_ps; });
    for (auto it = pending_.begin(); it != later; ++it)
        if (hi_ == kNever || it->time_ps <= hi_) write_change(*it);
    pending_.erase(pending_.begin(), later);
    written_to_ = horizon;
    if (!out_) throw std::runtime_error(write_error(path_, errno ? errno : EIO));
}

void Tracer::window_floor(std::uint64_t floor_ps) {
    if (lo_ == kNever) floor_ = std::max(floor_, floor_ps);
}

void Tracer::window_start(std::uint64_t start_ps) {
    if (lo_ != kNever) return;
    // Changes before the floor were folded: a start before it would have lost them.
    if (start_ps < floor_) ++figures_.late_changes;
    lo_ = start_ps;
    floor_ = std::max(floor_, start_ps);
}

void Tracer::window_end(std::uint64_t end_ps) {
    if (hi_ != kNever) return;
    hi_ = end_ps;
    pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                  [end_ps](const Change& c) { return c.time_ps > end_ps; }),
                   pending_.end());
}

bool Tracer::finish() {
    if (!out_.is_open()) return true;
    const bool started = lo_ != kNever;
    if (started) advance(kNever);
    out_.close();
    if (!out_) throw std::runtime_error(write_error(path_, errno ? errno : EIO));
    figures_.start_ps = started ? lo_ : 0;
    figures_.end_ps = hi_;
    pending_.clear();
    pending_.shrink_to_fit();
    return started;
}

}  // namespace binofeat::model
