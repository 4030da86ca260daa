#include "rectifier/rectifier_base.hpp"

#include <algorithm>
#include <cstring>

#include "io/params.hpp"
#include "rectifier/rectifier.hpp"
#include "rectifier/rectifier_cycle.hpp"

namespace binofeat::model {

int lut_field_bits(int width, int height, int frac_bits) {
    const std::int64_t largest = static_cast<std::int64_t>(std::max(width, height) - 1)
                                 << frac_bits;
    int bits = 1;
    while ((std::int64_t{1} << bits) <= largest) ++bits;
    return bits + 1;  // and a sign bit for the outside marker
}

int lut_entry_bytes(int width, int height, int frac_bits) {
    return (2 * lut_field_bits(width, height, frac_bits) + 7) / 8;
}

std::vector<std::uint8_t> pack_lut(const RectifyMap& map) {
    const int bits = lut_field_bits(map.width, map.height, map.frac_bits);
    const auto bytes =
        static_cast<std::size_t>(lut_entry_bytes(map.width, map.height, map.frac_bits));
    const std::uint64_t mask = (std::uint64_t{1} << bits) - 1;
    std::vector<std::uint8_t> out(map.src_x.size() * bytes);
    for (std::size_t i = 0; i < map.src_x.size(); ++i) {
        const std::uint64_t e = (static_cast<std::uint64_t>(map.src_x[i]) & mask) |
                                ((static_cast<std::uint64_t>(map.src_y[i]) & mask) << bits);
        for (std::size_t b = 0; b < bytes; ++b)
            out[i * bytes + b] = static_cast<std::uint8_t>(e >> (8 * b));
    }
    return out;
}

std::unique_ptr<RectifierBase> make_rectifier(
    sc_core::sc_module_name name, const RectifierConfig& cfg, int width, int height, int cameras,
    int lanes, const AxiPort& port, const Clock& pl, const AddressMap& map, FrameBuffers& buffers,
    const RectifyMap* maps[2], Stats& stats, Tracer& tracer, const ClockTick* twin_clock) {
    if (twin_clock == nullptr) {
        return std::make_unique<Rectifier>(name, cfg, width, height, cameras, lanes, port, pl, map,
                                           buffers, maps, stats, tracer);
    }
    return std::make_unique<RectifierCycle>(name, cfg, width, height, cameras, lanes, port, pl, map,
                                            buffers, maps, stats, tracer, *twin_clock);
}

RectifierBase::RectifierBase(sc_core::sc_module_name name, const RectifierConfig& cfg, int width,
                             int height, int cameras, const AxiPort& port, const Clock& pl,
                             const AddressMap& map, FrameBuffers& buffers,
                             const RectifyMap* maps[2], Stats& stats, Tracer& tracer)
    : sc_module(name),
      rect2ddr("rect2ddr"),
      width_(width),
      height_(height),
      pl_(pl),
      stats_(stats),
      tracer_(tracer),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))),
      cfg_(cfg),
      cameras_(cameras),
      port_(port),
      map_(map),
      buffers_(buffers),
      maps_{maps[0], maps[1]},
      read_activity_(stats.activity(std::string(basename()) + ".read",
                                    tracer.probe(basename(), "read_busy", 1))) {
    stats.part_of(std::string(basename()) + ".read", basename());
    for (int c = 0; c < cameras; ++c) compute_tables(c);
    lut_row_bytes_ = static_cast<std::size_t>(width) *
                     static_cast<std::size_t>(lut_entry_bytes(width, height, cfg.frac_bits));
    lut_scratch_.resize(lut_row_bytes_);
}

// Which source rows each output row of camera c needs, and which the line buffer must keep.
void RectifierBase::compute_tables(int c) {
    const int h = height_;
    identity_[c] = maps_[c]->is_identity();
    need_[c].assign(static_cast<std::size_t>(h), -1);
    keep_from_[c].assign(static_cast<std::size_t>(h) + 1, h);
    for (int y = 0; y < h; ++y) {
        const auto rows = maps_[c]->source_rows(y);
        need_[c][static_cast<std::size_t>(y)] = rows.second >= rows.first ? rows.second : -1;
    }
    for (int y = h - 1; y >= 0; --y) {
        const auto rows = maps_[c]->source_rows(y);
        const int first = rows.second >= rows.first ? rows.first : h;
        keep_from_[c][static_cast<std::size_t>(y)] =
            std::min(first, keep_from_[c][static_cast<std::size_t>(y) + 1]);
    }
    first_row_[c] = keep_from_[c][0];
    last_row_[c] = *std::max_element(need_[c].begin(), need_[c].end());
    // The buffer must hold every row from the oldest still needed to the newest needed.
    int span = 1;
    for (int y = 0; y < h; ++y)
        span = std::max(span, need_[c][static_cast<std::size_t>(y)] -
                                  keep_from_[c][static_cast<std::size_t>(y)] + 1);
    if (span > cfg_.line_buffer_lines) {
        throw ParamError("rectifier.line_buffer_lines=" + std::to_string(cfg_.line_buffer_lines) +
                         " is smaller than the " + std::to_string(span) +
                         " source rows the rectification map needs at once");
    }
    if (!identity_[c] && cfg_.map == "lut_ddr") lut_in_ddr_ = true;
}

void RectifierBase::add_lane(const std::string& suffix) {
    auto lane = std::make_unique<Lane>();
    lane->fill = Stats::Level(stats_, std::string(basename()) + ".line_buffer" + suffix);
    lane->used_probe = tracer_.probe(basename(), "line_buffer" + suffix + "_rows", 11);
    lane->line = tracer_.probe(basename(), "line" + suffix, line_probe_bits(height_));
    lane->frame = tracer_.probe(basename(), "frame" + suffix, 16);
    lanes_.push_back(std::move(lane));
}

void RectifierBase::start_read_engines(int lane) {
    SC_HAS_PROCESS(RectifierBase);
    if (lane == 0) {
        SC_THREAD(reader_0);
        if (lut_in_ddr_) SC_THREAD(lut_reader_0);
    } else {
        SC_THREAD(reader_1);
        if (lut_in_ddr_) SC_THREAD(lut_reader_1);
    }
}

nlohmann::ordered_json RectifierBase::map_figures() const {
    int real = 0;
    for (int c = 0; c < cameras_; ++c) real += identity_[c] ? 0 : 1;
    const int entry = lut_entry_bytes(width_, height_, cfg_.frac_bits);
    const std::uint64_t table = static_cast<std::uint64_t>(width_) * height_ * entry;
    nlohmann::ordered_json j;
    j["map"] = real == 0 ? "identity" : cfg_.map;
    j["lut_entry_bits"] = 2 * lut_field_bits(width_, height_, cfg_.frac_bits);
    j["lut_bytes_per_camera"] = real == 0 ? 0 : table;
    j["lut_bytes_read"] = stats_.counter("rectifier.lut_bytes_read");
    j["lut_wait_cycles"] = stats_.counter("rectifier.lut_wait_cycles");
    // On chip: the whole tables (lut_bram), or each lane's LUT FIFO (lut_ddr).
    std::uint64_t bits = 0;
    if (real > 0 && cfg_.map == "lut_bram") bits = table * 8 * static_cast<std::uint64_t>(real);
    if (lut_in_ddr_)
        bits = lut_row_bytes_ * 8 * static_cast<std::uint64_t>(cfg_.lut_fifo_rows) * lanes_.size();
    j["on_chip_bits"] = bits;
    return j;
}

int RectifierBase::camera_of(int lane, std::uint64_t image) const {
    return lanes() == 1 ? static_cast<int>(image % static_cast<std::uint64_t>(cameras_)) : lane;
}

// Frame k's banks. Lane 0 takes them from the frame buffers; lane 1 waits for lane 0 to have
// taken them.
FrameBuffers::Pair RectifierBase::pair(int lane, int k) {
    if (lane == 0) {
        const FrameBuffers::Pair p = buffers_.wait_pair();
        if (lanes() > 1) {
            pairs_[k] = p;
            pair_taken_.notify(sc_core::SC_ZERO_TIME);
        }
        return p;
    }
    while (pairs_.count(k) == 0) sc_core::wait(pair_taken_);
    const FrameBuffers::Pair p = pairs_[k];
    pairs_.erase(k);
    return p;
}

void RectifierBase::level(Lane& lane) {
    lane.used_probe.set(static_cast<std::uint64_t>(lane.used));
    lane.fill.set(static_cast<std::uint64_t>(cfg_.line_buffer_lines),
                  static_cast<std::uint64_t>(lane.used), sc_core::sc_time_stamp());
}

// A row's bursts are outstanding together; the row is in the buffer when the last one returns.
void RectifierBase::read_rows(std::uint64_t address, std::uint8_t* data, std::size_t bytes,
                              unsigned engine) {
    const sc_core::sc_time begin = sc_core::sc_time_stamp();
    AxiMaster master = port_.master(axi_id::rectifier, &in_flight_);
    master.engine = engine;
    sc_core::wait(
        burst_run(rect2ddr, master, tlm::TLM_READ_COMMAND, address, data, bytes).response);
    read_activity_.add(begin, sc_core::sc_time_stamp());
}

void RectifierBase::reader(int l) {
    Lane& lane = *lanes_[static_cast<std::size_t>(l)];
    const std::string name = basename();
    const int per_frame = lanes() == 1 ? cameras_ : 1;
    for (int k = 0;; ++k) {
        const FrameBuffers::Pair p = pair(l, k);
        for (int i = 0; i < per_frame; ++i) {
            const int c = camera_of(l, lane.images);
            auto job = std::make_shared<Job>();
            job->frame = k;
            job->camera = c;
            job->bank = p.bank[c];
            job->index = lane.images++;
            job->source = ImageU8(width_, height_);
            job->loaded = job->evicted = first_row_[c];
            lane.jobs.push_back(job);
            lane.changed.notify(sc_core::SC_ZERO_TIME);
            for (int r = first_row_[c]; r <= last_row_[c]; ++r) {
                const sc_core::sc_time wait_from = sc_core::sc_time_stamp();
                while (lane.used >= cfg_.line_buffer_lines) sc_core::wait(lane.changed);
                stats_.stall(name, "line_buffer", sc_core::sc_time_stamp() - wait_from);
                read_rows(map_.bank(c, job->bank) + static_cast<std::uint64_t>(r) * width_,
                          job->source.row(r), static_cast<std::size_t>(width_),
                          2 * static_cast<unsigned>(l));
                job->loaded = r + 1;
                ++lane.used;
                level(lane);
                lane.changed.notify(sc_core::SC_ZERO_TIME);
            }
            buffers_.release(c, job->bank);
        }
    }
}

// Streams the lane's LUT rows, image after image, into the LUT FIFO.
void RectifierBase::lut_reader(int l) {
    Lane& lane = *lanes_[static_cast<std::size_t>(l)];
    const auto h = static_cast<std::uint64_t>(height_);
    const auto depth = static_cast<std::uint64_t>(cfg_.lut_fifo_rows);
    for (std::uint64_t g = 0;; ++g) {
        const int c = camera_of(l, g / h);
        const auto y = static_cast<int>(g % h);
        while (lane.lut_loaded - lane.lut_used >= depth) sc_core::wait(lane.changed);
        if (!identity_[c]) {
            read_rows(map_.lut(c) + static_cast<std::uint64_t>(y) * lut_row_bytes_,
                      lut_scratch_.data(), lut_row_bytes_, 2 * static_cast<unsigned>(l) + 1);
            stats_.count("rectifier.lut_bytes_read", lut_row_bytes_);
        }
        ++lane.lut_loaded;
        lane.changed.notify(sc_core::SC_ZERO_TIME);
    }
}

void RectifierBase::evict(Lane& lane, Job& job, int below) {
    const int n = std::min(below, job.loaded) - job.evicted;
    if (n <= 0) return;
    job.evicted += n;
    lane.used -= n;
    level(lane);
    lane.changed.notify(sc_core::SC_ZERO_TIME);
}

bool RectifierBase::source_rows_loaded(const Job& job, int y) const {
    return job.loaded > need_[job.camera][static_cast<std::size_t>(y)];
}

bool RectifierBase::lut_row_loaded(const Lane& lane, const Job& job, int y) const {
    const std::uint64_t lut_row =
        job.index * static_cast<std::uint64_t>(height_) + static_cast<std::uint64_t>(y);
    return !lut_in_ddr_ || lane.lut_loaded > lut_row;
}

void RectifierBase::count_lut_wait(std::uint64_t cycles) {
    stats_.count("rectifier.lut_wait_cycles", cycles);
}

void RectifierBase::rectify_row(Job& job, int y, std::uint8_t* row) const {
    if (identity_[job.camera]) {
        std::copy_n(job.source.row(y), width_, row);
        return;
    }
    if (!job.asked) {
        job.asked = true;
        job.checked = first_row_[job.camera];  // the rows above are never read
        const auto& frames = stats_.frames();
        const auto k = static_cast<std::size_t>(job.frame);
        if (expected_ && k < frames.size() && frames[k].camera_frame >= 0)
            job.expected = expected_(job.camera, frames[k].camera_frame);
        const ExpectedImage* x = job.expected.get();
        if (x != nullptr && (!x->camera || !x->rectified || x->camera->width != width_ ||
                             x->camera->height != height_ || x->rectified->width != width_ ||
                             x->rectified->height != height_))
            job.expected.reset();
    }
    // Every source row output row y reads (below need_[y] + 1, all loaded) as expected?
    const int needed = need_[job.camera][static_cast<std::size_t>(y)] + 1;
    for (; job.expected && job.checked < needed; ++job.checked) {
        const auto w = static_cast<std::size_t>(width_);
        if (std::memcmp(job.source.row(job.checked), job.expected->camera->row(job.checked), w))
            job.expected.reset();
    }
    if (job.expected) {
        std::copy_n(job.expected->rectified->row(y), width_, row);
    } else {
        remap_row(job.source, *maps_[job.camera], y, row);
    }
}

void RectifierBase::row_sent(Lane& lane, Job& job, int y) {
    if (lut_in_ddr_) {
        ++lane.lut_used;
        lane.changed.notify(sc_core::SC_ZERO_TIME);
    }
    evict(lane, job, keep_from_[job.camera][static_cast<std::size_t>(y) + 1]);
}

void RectifierBase::image_sent(Lane& lane, Job& job, const sc_core::sc_time& start,
                               const sc_core::sc_time& end) {
    evict(lane, job, height_);
    stats_.stage(basename(), job.frame, start, end, job.camera);
    lane.jobs.pop_front();
}

}  // namespace binofeat::model
