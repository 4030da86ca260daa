// The rectifier's output engine as a cycle-level twin (check mode): one SC_METHOD per lane,
// stepped by the PL clock, driving TVALID/TDATA/TUSER/TLAST and sampling TREADY. It takes the
// rows the (shared) read engine put in the line buffer; its timing is its own: a row starts in
// the first cycle its source rows (and LUT entries) are there and the previous row has left,
// and a beat moves in each cycle the extractor is ready.
#include <algorithm>

#include "rectifier/rectifier.hpp"

namespace binofeat::model {

bool Rectifier::row_ready(const Lane& lane) const {
    const Job& job = *lane.job;
    const std::uint64_t lut_row =
        job.index * static_cast<std::uint64_t>(height_) + static_cast<std::uint64_t>(lane.y);
    return job.loaded > need_[job.camera][static_cast<std::size_t>(lane.y)] &&
           (!lut_in_ddr_ || lane.lut_loaded > lut_row);
}

void Rectifier::start_row(Lane& lane, std::uint64_t cycle) {
    const Job& job = *lane.job;
    const int w = width_;
    lane.offered = cycle;
    if (lane.y == 0) lane.image_start = cycle;
    lane.line.set(static_cast<std::uint64_t>(lane.y), pl_.at(cycle));
    if (identity_[job.camera]) {
        std::copy_n(job.source.row(lane.y), w, lane.row.begin());
    } else {
        remap_row(job.source, *maps_[job.camera], lane.y, lane.row.data());
    }
    // Rows after the first cannot stall: they are counted as they are offered.
    if (lane.y > 0) activity_.add(pl_.at(cycle), pl_.at(cycle + static_cast<std::uint64_t>(w)));
    lane.x = 0;
    lane.emitting = true;
}

void Rectifier::emit(int l) {
    Lane& lane = *lanes_[static_cast<std::size_t>(l)];
    StreamWires& out = *lane.wires;
    const std::uint64_t c = pl_.now_edge();
    const int w = width_, h = height_;
    const std::string name = basename();
    if (clock_->posedge() && lane.emitting && out.valid.read() && out.ready.read()) {
        // Beat x moved in the cycle that just ended.
        if (++lane.x == w) {
            const std::uint64_t first = c - static_cast<std::uint64_t>(w);
            if (first > lane.offered)
                stats_.stall(name, "feature_extractor", pl_.at(first) - pl_.at(lane.offered));
            if (lane.y == 0) activity_.add(pl_.at(std::max(first, lane.offered)), pl_.at(c));
            lane.emitting = false;
            if (lut_in_ddr_) {
                ++lane.lut_used;
                lane.changed.notify(sc_core::SC_ZERO_TIME);
            }
            Job& job = *lane.job;
            evict(lane, job, keep_from_[job.camera][static_cast<std::size_t>(lane.y) + 1]);
            if (++lane.y == h) {
                evict(lane, job, h);
                stats_.stage(name, job.frame, pl_.at(lane.image_start), pl_.at(c), job.camera);
                lane.jobs.pop_front();
                lane.job.reset();
            }
        }
    }
    while (!lane.emitting) {
        if (!lane.job) {
            if (lane.jobs.empty()) {
                out.valid.write(false);
                lane.valid.set(0, pl_.at(c));
                next_trigger(lane.changed);
                return;
            }
            lane.job = lane.jobs.front();
            lane.y = 0;
            lane.frame.set(static_cast<std::uint64_t>(lane.job->frame), pl_.at(c));
        }
        // Woken between edges, a row can only start at the next one.
        if (sc_core::sc_time_stamp() != pl_.at(c)) {
            next_trigger();
            return;
        }
        if (!row_ready(lane)) {
            const Job& job = *lane.job;
            if (!lane.lut_waiting &&
                job.loaded > need_[job.camera][static_cast<std::size_t>(lane.y)]) {
                lane.lut_waiting = true;
                lane.lut_from = c;
            }
            out.valid.write(false);
            lane.valid.set(0, pl_.at(c));
            next_trigger(lane.changed);
            return;
        }
        if (lane.lut_waiting && c > lane.lut_from)
            stats_.count("rectifier.lut_wait_cycles", c - lane.lut_from);
        lane.lut_waiting = false;
        start_row(lane, c);
    }
    const Job& job = *lane.job;
    out.valid.write(true);
    lane.valid.set(1, pl_.at(c));
    out.data.write(lane.row[static_cast<std::size_t>(lane.x)]);
    out.sof.write(lane.y == 0 && lane.x == 0);
    out.eol.write(lane.x == w - 1);
    out.eof.write(lane.x == w - 1 && lane.y == h - 1);
    out.frame.write(job.frame);
    out.camera.write(job.camera);
    out.line.write(lane.y);
    out.column.write(lane.x);
    next_trigger();  // the next clock edge
}

}  // namespace binofeat::model
