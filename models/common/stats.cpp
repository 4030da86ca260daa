#include "stats.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace binofeat::model {

Stats::Frame& Stats::frame(int f) {
    if (static_cast<std::size_t>(f) >= frames_.size())
        frames_.resize(static_cast<std::size_t>(f) + 1);
    return frames_[static_cast<std::size_t>(f)];
}

void Stats::stage(const std::string& name, int f, const sc_core::sc_time& start,
                  const sc_core::sc_time& end) {
    Span& s = frame(f).stages[name];
    s.start_ps = std::min<std::uint64_t>(s.start_ps, start.value());
    s.end_ps = std::max<std::uint64_t>(s.end_ps, end.value());
}

void Stats::busy(const std::string& name, const sc_core::sc_time& d) {
    busy_ps_[name] += d.value();
}

void Stats::level(const std::string& name, std::uint64_t capacity, std::uint64_t lvl,
                  const sc_core::sc_time& t) {
    Buffer& b = buffers_[name];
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
}

bool Stats::frame_span(int first, int last, sc_core::sc_time& start, sc_core::sc_time& end) const {
    std::uint64_t lo = ~std::uint64_t{0}, hi = 0;
    for (int f = std::max(first, 0); f <= last && static_cast<std::size_t>(f) < frames_.size();
         ++f) {
        const Frame& fr = frames_[static_cast<std::size_t>(f)];
        lo = std::min(lo, fr.first_pixel_ps);
        for (const auto& [name, sp] : fr.stages) {
            lo = std::min(lo, sp.start_ps);
            hi = std::max(hi, sp.end_ps);
        }
    }
    if (hi == 0) return false;
    start = sc_core::sc_time(static_cast<double>(lo), sc_core::SC_PS);
    end = sc_core::sc_time(static_cast<double>(hi), sc_core::SC_PS);
    return true;
}

void Stats::frame_value(int f, const std::string& name, std::uint64_t v) {
    frame(f).values[name] = v;
}

void Stats::ddr_bytes(const sc_core::sc_time& t, std::uint64_t bytes) {
    const std::size_t bin = static_cast<std::size_t>(cycles(t) / kDdrBinCycles);
    if (bin >= ddr_bins_.size()) ddr_bins_.resize(bin + 1, 0);
    ddr_bins_[bin] += bytes;
}

Stats::Summary Stats::summary(double pl_mhz) const {
    Summary s;
    // Throughput is measured where every frame passes at the bottleneck's pace without the
    // jitter of later stages: the start of each frame's left-image extraction (a stalled
    // extractor, a slow camera or a slow matcher all show there).
    std::vector<std::uint64_t> starts;
    std::vector<double> lat;
    // Every frame that entered the extractor counts, finished or not: a frame the extractor
    // started while the run's last frames drained downstream was paced by the bottleneck too.
    for (const auto& f : frames_) {
        const auto it = f.stages.find("extract_L");
        if (it != f.stages.end()) starts.push_back(it->second.start_ps);
        if (f.done) lat.push_back(static_cast<double>(f.done_ps - f.first_pixel_ps) / pl_ps_);
    }
    // The second half of the run: by then the pipeline has filled and a bottleneck anywhere
    // downstream (matcher, DMA, processor, Ethernet) has pushed back to the extractor.
    if (starts.size() >= 2) {
        const std::size_t first = starts.size() >= 4 ? starts.size() / 2 : starts.size() - 2;
        s.frame_period_cycles = static_cast<double>(starts.back() - starts[first]) / pl_ps_ /
                                static_cast<double>(starts.size() - 1 - first);
        s.fps = pl_mhz * 1e6 / s.frame_period_cycles;
    }
    if (!lat.empty()) {
        s.latency_min = *std::min_element(lat.begin(), lat.end());
        s.latency_max = *std::max_element(lat.begin(), lat.end());
        double sum = 0;
        for (double v : lat) sum += v;
        s.latency_mean = sum / lat.size();
    }
    return s;
}

std::string Stats::json(double pl_mhz, const sc_core::sc_time& end, int indent) const {
    const std::string pad(static_cast<std::size_t>(indent), ' ');
    const Summary s = summary(pl_mhz);
    const std::uint64_t end_cycles = cycles(end);
    std::ostringstream os;
    os << std::setprecision(12);
    os << pad << "\"fps\": " << s.fps << ",\n";
    os << pad << "\"frame_period_cycles\": " << s.frame_period_cycles << ",\n";
    os << pad << "\"latency_cycles\": {\"min\": " << s.latency_min
       << ", \"mean\": " << s.latency_mean << ", \"max\": " << s.latency_max << "},\n";
    os << pad << "\"simulated_cycles\": " << end_cycles << ",\n";
    os << pad << "\"stages\": {";
    bool first = true;
    for (const auto& [name, ps] : busy_ps_) {
        os << (first ? "" : ",") << "\n"
           << pad << "  \"" << name << "\": {\"busy_cycles\": " << ps / pl_ps_
           << ", \"utilisation\": "
           << (end_cycles ? static_cast<double>(ps / pl_ps_) / end_cycles : 0) << "}";
        first = false;
    }
    os << "\n" << pad << "},\n" << pad << "\"buffers\": {";
    first = true;
    for (const auto& [name, b] : buffers_) {
        long double weighted = b.weighted;
        if (end.value() > b.last_ps)
            weighted += static_cast<long double>(b.last) * (end.value() - b.last_ps);
        const double mean = end.value() ? static_cast<double>(weighted / end.value()) : 0;
        os << (first ? "" : ",") << "\n"
           << pad << "  \"" << name << "\": {\"capacity\": " << b.capacity << ", \"max\": " << b.max
           << ", \"mean\": " << mean << "}";
        first = false;
    }
    os << "\n" << pad << "},\n" << pad << "\"counters\": {";
    first = true;
    for (const auto& [name, v] : counters_) {
        os << (first ? "" : ",") << "\n" << pad << "  \"" << name << "\": " << v;
        first = false;
    }
    os << "\n" << pad << "},\n" << pad << "\"frames\": [";
    for (std::size_t i = 0; i < frames_.size(); ++i) {
        const Frame& f = frames_[i];
        os << (i ? "," : "") << "\n"
           << pad << "  {\"frame\": " << i << ", \"camera_frame\": " << f.camera_frame
           << ", \"first_pixel_cycle\": " << (f.first_pixel_ps + pl_ps_ - 1) / pl_ps_
           << ", \"done_cycle\": " << (f.done ? (f.done_ps + pl_ps_ - 1) / pl_ps_ : 0)
           << ", \"latency_cycles\": "
           << (f.done ? static_cast<double>(f.done_ps - f.first_pixel_ps) / pl_ps_ : 0);
        for (const auto& [name, v] : f.values) os << ", \"" << name << "\": " << v;
        os << ", \"stages\": {";
        bool fs = true;
        for (const auto& [name, sp] : f.stages) {
            os << (fs ? "" : ", ") << "\"" << name
               << "\": {\"start\": " << (sp.start_ps + pl_ps_ - 1) / pl_ps_
               << ", \"end\": " << (sp.end_ps + pl_ps_ - 1) / pl_ps_ << "}";
            fs = false;
        }
        os << "}}";
    }
    os << "\n"
       << pad << "],\n"
       << pad << "\"ddr_timeline\": {\"bin_cycles\": " << kDdrBinCycles << ", \"bytes\": [";
    for (std::size_t i = 0; i < ddr_bins_.size(); ++i) os << (i ? "," : "") << ddr_bins_[i];
    os << "]}";
    return os.str();
}

}  // namespace binofeat::model
