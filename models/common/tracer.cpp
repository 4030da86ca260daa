#include "tracer.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

namespace binofeat::model {

void Probe::set(std::uint64_t value, const sc_core::sc_time& t) {
    if (tracer_ != nullptr) tracer_->record(id_, value, t);
}

void Tracer::enable(std::vector<std::string> blocks, Window window) {
    enabled_ = true;
    blocks_ = std::move(blocks);
    window_ = window;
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
    changes_.push_back({0, p.id_, 0});  // every signal starts at 0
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

void Tracer::record(int id, std::uint64_t value, const sc_core::sc_time& t) {
    changes_.push_back({t.value(), id, value});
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

std::size_t Tracer::write(const std::string& path) const {
    std::vector<Change> sorted = changes_;
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const Change& a, const Change& b) { return a.time_ps < b.time_ps; });
    const std::string tmp = path + ".tmp";
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write '" + path + "'");
    out << "$date simulated $end\n$version binofeat-sim $end\n$timescale 1ps $end\n";
    // Scopes: block names split at '.'.
    std::map<std::string, std::vector<int>> by_block;
    for (std::size_t i = 0; i < signals_.size(); ++i)
        by_block[signals_[i].block].push_back(static_cast<int>(i));
    out << "$scope module soc $end\n";
    for (const auto& [block, ids] : by_block) {
        int depth = 0;
        std::size_t start = 0;
        while (true) {
            const auto dot = block.find('.', start);
            out << "$scope module " << block.substr(start, dot - start) << " $end\n";
            ++depth;
            if (dot == std::string::npos) break;
            start = dot + 1;
        }
        for (int id : ids) {
            out << "$var wire " << signals_[id].width << ' ' << vcd_id(id) << ' '
                << signals_[id].name << " $end\n";
        }
        for (int d = 0; d < depth; ++d) out << "$upscope $end\n";
    }
    out << "$upscope $end\n$enddefinitions $end\n";
    const std::uint64_t lo = window_.start.value(), hi = window_.end.value();
    std::vector<std::uint64_t> current(signals_.size(), ~std::uint64_t{0});
    std::size_t written = 0;
    std::uint64_t last_time = ~std::uint64_t{0};
    auto emit = [&](int id, std::uint64_t v) {
        const int w = signals_[id].width;
        if (w == 1) {
            out << (v & 1) << vcd_id(id) << '\n';
        } else {
            out << 'b';
            bool leading = true;
            for (int b = w - 1; b >= 0; --b) {
                const bool bit = (v >> b) & 1;
                if (bit) leading = false;
                if (!leading || b == 0) out << (bit ? '1' : '0');
            }
            out << ' ' << vcd_id(id) << '\n';
        }
        ++written;
    };
    // Values before the window are folded into the window's first time stamp.
    std::size_t i = 0;
    for (; i < sorted.size() && sorted[i].time_ps < lo; ++i)
        current[sorted[i].id] = sorted[i].value;
    out << '#' << lo << "\n$dumpvars\n";
    for (std::size_t id = 0; id < signals_.size(); ++id) {
        emit(static_cast<int>(id), current[id] == ~std::uint64_t{0} ? 0 : current[id]);
    }
    out << "$end\n";
    last_time = lo;
    for (; i < sorted.size() && sorted[i].time_ps <= hi; ++i) {
        const Change& c = sorted[i];
        if (current[c.id] == c.value) continue;
        current[c.id] = c.value;
        if (c.time_ps != last_time) {
            out << '#' << c.time_ps << '\n';
            last_time = c.time_ps;
        }
        emit(c.id, c.value);
    }
    out.close();
    if (!out || std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error("cannot write '" + path + "'");
    }
    return written;
}

}  // namespace binofeat::model
