#include "rectifier.hpp"

#include <algorithm>

#include "common/axi.hpp"
#include "common/stream.hpp"
#include "params.hpp"

namespace binofeat::model {

Rectifier::Rectifier(sc_core::sc_module_name name, const SocConfig& cfg, const Clock& pl,
                     const AddressMap& map, FrameBuffers& buffers, const RectifyMap* maps[2],
                     Stats& stats, Tracer& tracer)
    : sc_module(name),
      rect2ddr("rect2ddr"),
      rect2fe("rect2fe"),
      cfg_(cfg),
      pl_(pl),
      map_(map),
      buffers_(buffers),
      maps_{maps[0], maps[1]},
      stats_(stats),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))),
      read_activity_(stats.activity(std::string(basename()) + ".read",
                                    tracer.probe(basename(), "read_busy", 1))) {
    for (int c = 0; c < cfg.cameras(); ++c) {
        const int h = cfg.height;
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
        if (span > cfg.rect.line_buffer_lines) {
            throw ParamError(
                "rect.line_buffer_lines=" + std::to_string(cfg.rect.line_buffer_lines) +
                " is smaller than the " + std::to_string(span) +
                " source rows the rectification map needs at once");
        }
    }
    used_probe_ = tracer.probe(basename(), "line_buffer_rows", 11);
    line_ = tracer.probe(basename(), "line", 11);
    frame_ = tracer.probe(basename(), "frame", 16);
    SC_HAS_PROCESS(Rectifier);
    SC_THREAD(reader);
    SC_THREAD(writer);
}

void Rectifier::reader() {
    const unsigned burst = static_cast<unsigned>(cfg_.ddr.beat_bytes * cfg_.ddr.burst_beats);
    const auto outstanding = static_cast<unsigned>(cfg_.ddr.outstanding);
    const std::string name = basename();
    for (int k = 0;; ++k) {
        const FrameBuffers::Pair pair = buffers_.wait_pair();
        stats_.frame_source(k, pair.camera_frame, pair.first_pixel);
        for (int c = 0; c < cfg_.cameras(); ++c) {
            stats_.stage(c ? "capture_R" : "capture_L", k, pair.capture_start[c],
                         pair.capture_end[c]);
        }
        for (int c = 0; c < cfg_.cameras(); ++c) {
            auto job = std::make_shared<Job>();
            job->frame = k;
            job->camera = c;
            job->bank = pair.bank[c];
            job->source = ImageU8(cfg_.width, cfg_.height);
            job->loaded = job->evicted = first_row_[c];
            jobs_.push_back(job);
            changed_.notify(sc_core::SC_ZERO_TIME);
            for (int r = first_row_[c]; r <= last_row_[c]; ++r) {
                const sc_core::sc_time wait_from = sc_core::sc_time_stamp();
                while (used_ >= cfg_.rect.line_buffer_lines) sc_core::wait(changed_);
                stats_.stall(name, "line_buffer", sc_core::sc_time_stamp() - wait_from);
                const sc_core::sc_time begin = sc_core::sc_time_stamp();
                const std::uint64_t base =
                    map_.bank(c, job->bank) + static_cast<std::uint64_t>(r) * cfg_.width;
                // A row's bursts are outstanding together; the row is in the buffer when the
                // last one returns.
                sc_core::wait(burst_run(rect2ddr, tlm::TLM_READ_COMMAND, base, job->source.row(r),
                                        static_cast<std::size_t>(cfg_.width), burst, outstanding)
                                  .response);
                read_activity_.add(begin, sc_core::sc_time_stamp());
                job->loaded = r + 1;
                ++used_;
                used_probe_.set(static_cast<std::uint64_t>(used_));
                stats_.level(name + ".line_buffer",
                             static_cast<std::uint64_t>(cfg_.rect.line_buffer_lines),
                             static_cast<std::uint64_t>(used_), sc_core::sc_time_stamp());
                changed_.notify(sc_core::SC_ZERO_TIME);
            }
            buffers_.release(c, job->bank);
        }
    }
}

void Rectifier::evict(Job& job, int below) {
    const int n = std::min(below, job.loaded) - job.evicted;
    if (n <= 0) return;
    job.evicted += n;
    used_ -= n;
    used_probe_.set(static_cast<std::uint64_t>(used_));
    stats_.level(std::string(basename()) + ".line_buffer",
                 static_cast<std::uint64_t>(cfg_.rect.line_buffer_lines),
                 static_cast<std::uint64_t>(used_), sc_core::sc_time_stamp());
    changed_.notify(sc_core::SC_ZERO_TIME);
}

void Rectifier::writer() {
    const int w = cfg_.width, h = cfg_.height;
    std::vector<std::uint8_t> row(static_cast<std::size_t>(w));
    std::uint64_t next_cycle = 0;
    const std::string name = basename();
    while (true) {
        while (jobs_.empty()) sc_core::wait(changed_);
        std::shared_ptr<Job> job = jobs_.front();
        const int c = job->camera;
        sc_core::sc_time image_start;
        frame_.set(static_cast<std::uint64_t>(job->frame));
        for (int y = 0; y < h; ++y) {
            while (job->loaded <= need_[c][static_cast<std::size_t>(y)]) sc_core::wait(changed_);
            next_cycle = std::max(next_cycle, pl_.now_edge());
            pl_.wait_until(next_cycle);
            if (y == 0) image_start = sc_core::sc_time_stamp();
            line_.set(static_cast<std::uint64_t>(y));
            if (identity_[c]) {
                std::copy_n(job->source.row(y), w, row.begin());
            } else {
                remap_row(job->source, *maps_[c], y, row.data());
            }
            const int beats_per_txn = cfg_.check_mode ? 1 : w;
            for (int x = 0; x < w; x += beats_per_txn) {
                StreamExt ext;
                ext.frame = job->frame;
                ext.camera = c;
                ext.line = y;
                ext.first_beat = x;
                ext.sof = y == 0 && x == 0;
                ext.eol = x + beats_per_txn >= w;
                ext.eof = ext.eol && y == h - 1;
                ext.beat_period = pl_.period();
                tlm::tlm_generic_payload p;
                stream_payload(p, row.data() + x, static_cast<unsigned>(beats_per_txn), ext);
                sc_core::sc_time d = sc_core::SC_ZERO_TIME;
                const sc_core::sc_time offered = sc_core::sc_time_stamp();
                // Only the first beat of an image can stall (the extractor waits for a
                // section): other transfers are recorded as they start.
                if (!ext.sof)
                    activity_.add(offered,
                                  offered + pl_.period() * static_cast<double>(beats_per_txn));
                rect2fe->b_transport(p, d);  // returns when the extractor has taken the beats
                p.clear_extension(&ext);
                if (!p.is_response_ok())
                    SC_REPORT_ERROR(name.c_str(), "the extractor refused a stream transfer");
                // The beats went one per cycle, after any stall of the extractor's input.
                const sc_core::sc_time taken =
                    sc_core::sc_time_stamp() - pl_.period() * static_cast<double>(beats_per_txn);
                if (taken > offered) stats_.stall(name, "feature_extractor", taken - offered);
                if (ext.sof) activity_.add(std::max(taken, offered), sc_core::sc_time_stamp());
            }
            next_cycle = pl_.now_edge();
            evict(*job, keep_from_[c][static_cast<std::size_t>(y) + 1]);
        }
        evict(*job, h);
        stats_.stage(name, job->frame, image_start, sc_core::sc_time_stamp(), c);
        jobs_.pop_front();
    }
}

}  // namespace binofeat::model
