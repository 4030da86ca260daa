#include "stats.hpp"

#include <algorithm>

namespace binofeat::model {

void Activity::add(std::uint64_t s, std::uint64_t e) {
    if (e <= s) return;
    if (last_activity_ps_ != nullptr) *last_activity_ps_ = std::max(*last_activity_ps_, e);
    // What the closed intervals cover already does not count again (an interval recorded when
    // its work has ended may reach back before the last one closed).
    s = std::max(s, closed_end_);
    if (e <= s) return;
    if (open_ && s < start_) {
        // An interval that began before the open one (engines or lanes that record when their
        // work has ended).
        if (e >= start_) {
            start_ = s;
            end_ = std::max(end_, e);
            edge(1, s);  // the open interval now rises earlier
            return;
        }
        closed_ps_ += e - s;  // on its own, between the closed ones and the open one
        edge(1, s);
        edge(0, e);
        closed_end_ = e;
        return;
    }
    if (open_ && s <= end_) {
        end_ = std::max(end_, e);
        return;
    }
    flush();
    start_ = s;
    end_ = e;
    open_ = true;
    // The rising edge is recorded now, the falling one when the interval closes, so that the
    // trace can be written while the run goes on (Tracer::advance).
    edge(1, s);
}

void Activity::flush() {
    if (!open_) return;
    closed_ps_ += end_ - start_;
    closed_end_ = end_;
    edge(0, end_);
    open_ = false;
}

void Activity::close_before(std::uint64_t t) {
    if (open_ && end_ < t) flush();
}

std::uint64_t Activity::busy_ps(std::uint64_t t) const {
    if (!open_ || t <= start_) return closed_ps_;
    return closed_ps_ + std::min(t, end_) - start_;
}

Activity& Stats::activity(const std::string& block, Probe busy) {
    auto it = activities_.find(block);
    if (it == activities_.end()) {
        it = activities_.emplace(block, Activity(busy, &last_activity_ps_)).first;
        id(activity_ids_, block);
        activity_order_.push_back(&it->second);
    }
    return it->second;
}

int Stats::id(std::map<std::string, int>& ids, const std::string& name) {
    return ids.emplace(name, static_cast<int>(ids.size())).first->second;
}

const Stats::Span* Stats::stage_span(const Frame& f, const std::string& name, int image) const {
    const auto it = stage_ids_.find(name);
    if (it == stage_ids_.end() || static_cast<std::size_t>(it->second) >= f.stages.size())
        return nullptr;
    const Frame::Stage& st = f.stages[static_cast<std::size_t>(it->second)];
    const Span& sp = image < 0 ? st.all : st.image[image ? 1 : 0];
    return sp.reached() ? &sp : nullptr;
}

std::uint64_t Stats::busy_at_done(const Frame& f, const std::string& name) const {
    const auto it = activity_ids_.find(name);
    if (it == activity_ids_.end() || static_cast<std::size_t>(it->second) >= f.busy_at_done.size())
        return kNoValue;
    return f.busy_at_done[static_cast<std::size_t>(it->second)];
}

void Stats::stall(const std::string& block, const std::string& queue, const sc_core::sc_time& d) {
    if (d == sc_core::SC_ZERO_TIME) return;
    stall_ps_[block][queue] += d.value();
}

void Stats::close_before(std::uint64_t t) {
    for (auto& [name, a] : activities_) a.close_before(t);
}

void Stats::flush() {
    for (auto& [name, a] : activities_) a.flush();
}

Stats::Frame& Stats::frame(int f) {
    if (static_cast<std::size_t>(f) >= frames_.size())
        frames_.resize(static_cast<std::size_t>(f) + 1);
    return frames_[static_cast<std::size_t>(f)];
}

void Stats::stage(const std::string& block, int f, const sc_core::sc_time& start,
                  const sc_core::sc_time& end, int image) {
    Frame& fr = frame(f);
    auto widen = [&](Span& s) {
        s.start_ps = std::min<std::uint64_t>(s.start_ps, start.value());
        s.end_ps = std::max<std::uint64_t>(s.end_ps, end.value());
    };
    const auto k = static_cast<std::size_t>(id(stage_ids_, block));
    if (k >= fr.stages.size()) fr.stages.resize(k + 1);
    widen(fr.stages[k].all);
    if (image >= 0) widen(fr.stages[k].image[image ? 1 : 0]);
    lost_since_progress_ = 0;
}

void Stats::record(Buffer& b, std::uint64_t capacity, std::uint64_t lvl,
                   const sc_core::sc_time& t) {
    b.capacity = capacity;
    const std::uint64_t now = t.value();
    if (now > b.last_ps) {
        b.weighted += static_cast<long double>(b.last) * (now - b.last_ps);
        b.last_ps = now;
    }
    b.last = lvl;
    b.max = std::max(b.max, lvl);
}

std::uint64_t Stats::counter(const std::string& name) const {
    const auto it = counters_.find(name);
    return it == counters_.end() ? 0 : it->second;
}

void Stats::frame_source(int f, int camera_frame, const sc_core::sc_time& first_pixel) {
    Frame& fr = frame(f);
    fr.camera_frame = camera_frame;
    fr.first_pixel_ps = first_pixel.value();
}

void Stats::frame_done(int f, const sc_core::sc_time& last_byte) {
    Frame& fr = frame(f);
    if (!fr.done) ++frames_done_;
    fr.done = true;
    fr.done_ps = last_byte.value();
    fr.busy_at_done.resize(activity_order_.size());
    for (std::size_t i = 0; i < activity_order_.size(); ++i)
        fr.busy_at_done[i] = activity_order_[i]->busy_ps(fr.done_ps);
    progress.notify(sc_core::SC_ZERO_TIME);
}

bool Stats::frame_span(int first, int last, sc_core::sc_time& start, sc_core::sc_time& end) const {
    std::uint64_t lo = ~std::uint64_t{0}, hi = 0;
    for (int f = std::max(first, 0); f <= last && static_cast<std::size_t>(f) < frames_.size();
         ++f) {
        const Frame& fr = frames_[static_cast<std::size_t>(f)];
        lo = std::min(lo, fr.first_pixel_ps);
        for (const Frame::Stage& st : fr.stages) {
            lo = std::min(lo, st.all.start_ps);
            hi = std::max(hi, st.all.end_ps);
        }
    }
    if (hi == 0) return false;
    start = sc_core::sc_time(static_cast<double>(lo), sc_core::SC_PS);
    end = sc_core::sc_time(static_cast<double>(hi), sc_core::SC_PS);
    return true;
}

void Stats::frame_value(int f, const std::string& name, std::uint64_t v) {
    Frame& fr = frame(f);
    const auto k = static_cast<std::size_t>(id(value_ids_, name));
    if (k >= fr.values.size()) fr.values.resize(k + 1, kNoValue);
    fr.values[k] = v;
}

void Stats::ddr_bytes(std::uint64_t t_ps, std::uint64_t bytes) {
    const std::size_t bin = static_cast<std::size_t>(cycles(t_ps) / kDdrBinCycles);
    if (bin >= ddr_bins_.size()) ddr_bins_.resize(bin + 1, 0);
    ddr_bins_[bin] += bytes;
}

}  // namespace binofeat::model
