#include "rectifier/rectifier.hpp"

#include <algorithm>

#include "common/axi.hpp"
#include "io/params.hpp"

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

Rectifier::Rectifier(sc_core::sc_module_name name, const RectifierConfig& cfg, int width,
                     int height, int cameras, int lanes, const AxiPort& port, const Clock& pl,
                     const AddressMap& map, FrameBuffers& buffers, const RectifyMap* maps[2],
                     Stats& stats, Tracer& tracer, const ClockTick* clock)
    : sc_module(name),
      rect2ddr("rect2ddr"),
      cfg_(cfg),
      width_(width),
      height_(height),
      cameras_(cameras),
      port_(port),
      pl_(pl),
      map_(map),
      buffers_(buffers),
      maps_{maps[0], maps[1]},
      stats_(stats),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))),
      read_activity_(stats.activity(std::string(basename()) + ".read",
                                    tracer.probe(basename(), "read_busy", 1))) {
    stats.part_of(std::string(basename()) + ".read", basename());
    for (int c = 0; c < cameras; ++c) {
        const int h = height;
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
        if (span > cfg.line_buffer_lines) {
            throw ParamError(
                "rectifier.line_buffer_lines=" + std::to_string(cfg.line_buffer_lines) +
                " is smaller than the " + std::to_string(span) +
                " source rows the rectification map needs at once");
        }
        if (!identity_[c] && cfg.map == "lut_ddr") lut_in_ddr_ = true;
    }
    lut_row_bytes_ = static_cast<std::size_t>(width) *
                     static_cast<std::size_t>(lut_entry_bytes(width, height, cfg.frac_bits));
    lut_scratch_.resize(lut_row_bytes_);
    clock_ = clock;

    for (int l = 0; l < lanes; ++l) {
        auto lane = std::make_unique<Lane>();
        const std::string suffix = lanes == 1 ? "" : (l ? "_R" : "_L");
        if (clock) {
            lane->wires = std::make_unique<StreamWires>();
            lane->row.resize(static_cast<std::size_t>(width));
            lane->valid = tracer.probe(basename(), "tvalid" + suffix, 1);
            lane->ready = tracer.probe(basename(), "tready" + suffix, 1);
        } else {
            lane->out = std::make_unique<StreamInitiatorSocket>(("rect2fe" + suffix).c_str());
        }
        lane->fill = Stats::Level(stats_, std::string(basename()) + ".line_buffer" + suffix);
        lane->used_probe = tracer.probe(basename(), "line_buffer" + suffix + "_rows", 11);
        lane->line = tracer.probe(basename(), "line" + suffix, 11);
        lane->frame = tracer.probe(basename(), "frame" + suffix, 16);
        lanes_.push_back(std::move(lane));
    }
    SC_HAS_PROCESS(Rectifier);
    SC_THREAD(reader_0);
    if (lut_in_ddr_) SC_THREAD(lut_reader_0);
    if (clock) {
        SC_METHOD(emit_0);
        sensitive << clock->posedge_event();
        dont_initialize();
    } else {
        SC_THREAD(writer_0);
    }
    if (lanes > 1) {
        SC_THREAD(reader_1);
        if (lut_in_ddr_) SC_THREAD(lut_reader_1);
        if (clock) {
            SC_METHOD(emit_1);
            sensitive << clock->posedge_event();
            dont_initialize();
        } else {
            SC_THREAD(writer_1);
        }
    }
}

nlohmann::ordered_json Rectifier::map_figures() const {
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

int Rectifier::camera_of(int lane, std::uint64_t image) const {
    return lanes() == 1 ? static_cast<int>(image % static_cast<std::uint64_t>(cameras_)) : lane;
}

// Frame k's banks. Lane 0 takes them from the frame buffers (and records where the frame came
// from); lane 1 waits for lane 0 to have taken them.
FrameBuffers::Pair Rectifier::pair(int lane, int k) {
    if (lane == 0) {
        const FrameBuffers::Pair p = buffers_.wait_pair();
        stats_.frame_source(k, p.camera_frame, p.first_pixel);
        for (int c = 0; c < cameras_; ++c) {
            stats_.stage(c ? "capture_R" : "capture_L", k, p.capture_start[c], p.capture_end[c]);
        }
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

void Rectifier::level(Lane& lane) {
    lane.used_probe.set(static_cast<std::uint64_t>(lane.used));
    lane.fill.set(static_cast<std::uint64_t>(cfg_.line_buffer_lines),
                  static_cast<std::uint64_t>(lane.used), sc_core::sc_time_stamp());
}

// A row's bursts are outstanding together; the row is in the buffer when the last one returns.
void Rectifier::read_rows(std::uint64_t address, std::uint8_t* data, std::size_t bytes,
                          unsigned engine) {
    const sc_core::sc_time begin = sc_core::sc_time_stamp();
    AxiMaster master = port_.master(axi_id::rectifier, &in_flight_);
    master.engine = engine;
    sc_core::wait(
        burst_run(rect2ddr, master, tlm::TLM_READ_COMMAND, address, data, bytes).response);
    read_activity_.add(begin, sc_core::sc_time_stamp());
}

void Rectifier::reader(int l) {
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
void Rectifier::lut_reader(int l) {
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

void Rectifier::evict(Lane& lane, Job& job, int below) {
    const int n = std::min(below, job.loaded) - job.evicted;
    if (n <= 0) return;
    job.evicted += n;
    lane.used -= n;
    level(lane);
    lane.changed.notify(sc_core::SC_ZERO_TIME);
}

void Rectifier::writer(int l) {
    Lane& lane = *lanes_[static_cast<std::size_t>(l)];
    StreamInitiatorSocket& out = *lane.out;
    const int w = width_, h = height_;
    std::vector<std::uint8_t> row(static_cast<std::size_t>(w));
    std::uint64_t next_cycle = 0;
    const std::string name = basename();
    while (true) {
        while (lane.jobs.empty()) sc_core::wait(lane.changed);
        std::shared_ptr<Job> job = lane.jobs.front();
        const int c = job->camera;
        sc_core::sc_time image_start;
        lane.frame.set(static_cast<std::uint64_t>(job->frame));
        for (int y = 0; y < h; ++y) {
            const std::uint64_t lut_row =
                job->index * static_cast<std::uint64_t>(h) + static_cast<std::uint64_t>(y);
            while (job->loaded <= need_[c][static_cast<std::size_t>(y)])
                sc_core::wait(lane.changed);
            // The row's source data is there; its LUT entries may not be yet.
            const sc_core::sc_time lut_from = sc_core::sc_time_stamp();
            while (lut_in_ddr_ && lane.lut_loaded <= lut_row) sc_core::wait(lane.changed);
            if (sc_core::sc_time_stamp() > lut_from)
                stats_.count("rectifier.lut_wait_cycles",
                             stats_.cycles(sc_core::sc_time_stamp() - lut_from));
            next_cycle = std::max(next_cycle, pl_.now_edge());
            pl_.wait_until(next_cycle);
            if (y == 0) image_start = sc_core::sc_time_stamp();
            lane.line.set(static_cast<std::uint64_t>(y));
            if (identity_[c]) {
                std::copy_n(job->source.row(y), w, row.begin());
            } else {
                remap_row(job->source, *maps_[c], y, row.data());
            }
            const int beats_per_txn = w;
            for (int x = 0; x < w; x += beats_per_txn) {
                StreamTransfer t;
                t.data = row.data() + x;
                t.beats = static_cast<unsigned>(beats_per_txn);
                t.frame = job->frame;
                t.camera = c;
                t.line = y;
                t.first_beat = x;
                t.sof = y == 0 && x == 0;
                t.eol = x + beats_per_txn >= w;
                t.eof = t.eol && y == h - 1;
                t.beat_period = pl_.period();
                sc_core::sc_time d = sc_core::SC_ZERO_TIME;
                const sc_core::sc_time offered = sc_core::sc_time_stamp();
                // Only the first beat of an image can stall (the extractor waits for a
                // section): other transfers are recorded as they start.
                if (!t.sof)
                    activity_.add(offered,
                                  offered + pl_.period() * static_cast<double>(beats_per_txn));
                out->b_transport(t, d);  // returns when the extractor has taken the beats
                if (!t.ok())
                    SC_REPORT_ERROR(name.c_str(), "the extractor refused a stream transfer");
                // The beats went one per cycle, after any stall of the extractor's input.
                const sc_core::sc_time taken =
                    sc_core::sc_time_stamp() - pl_.period() * static_cast<double>(beats_per_txn);
                if (taken > offered) stats_.stall(name, "feature_extractor", taken - offered);
                if (t.sof) activity_.add(std::max(taken, offered), sc_core::sc_time_stamp());
            }
            next_cycle = pl_.now_edge();
            if (lut_in_ddr_) {
                ++lane.lut_used;
                lane.changed.notify(sc_core::SC_ZERO_TIME);
            }
            evict(lane, *job, keep_from_[c][static_cast<std::size_t>(y) + 1]);
        }
        evict(lane, *job, h);
        stats_.stage(name, job->frame, image_start, sc_core::sc_time_stamp(), c);
        lane.jobs.pop_front();
    }
}

}  // namespace binofeat::model
