#include "rectifier/rectifier_cycle.hpp"

#include <algorithm>

namespace binofeat::model {

RectifierCycle::RectifierCycle(sc_core::sc_module_name name, const RectifierConfig& cfg, int width,
                               int height, int cameras, int lanes, const AxiPort& port,
                               const Clock& pl, const AddressMap& map, FrameBuffers& buffers,
                               const RectifyMap* maps[2], Stats& stats, Tracer& tracer,
                               const ClockTick& clock)
    : RectifierBase(name, cfg, width, height, cameras, port, pl, map, buffers, maps, stats, tracer),
      clock_(clock) {
    for (int l = 0; l < lanes; ++l) {
        const std::string suffix = lane_suffix(l, lanes);
        auto e = std::make_unique<Emitter>();
        e->row.resize(static_cast<std::size_t>(width));
        e->valid = tracer.probe(basename(), "tvalid" + suffix, 1);
        e->ready = tracer.probe(basename(), "tready" + suffix, 1);
        emitters_.push_back(std::move(e));
        add_lane(suffix);
    }
    SC_HAS_PROCESS(RectifierCycle);
    for (int l = 0; l < lanes; ++l) {
        start_read_engines(l);
        if (l == 0) {
            SC_METHOD(emit_0);
        } else {
            SC_METHOD(emit_1);
        }
        sensitive << clock.posedge_event();
        dont_initialize();
    }
}

void RectifierCycle::emit(int l) {
    Lane& lane = this->lane(l);
    Emitter& e = *emitters_[static_cast<std::size_t>(l)];
    StreamWires& out = e.wires;
    const std::uint64_t c = pl_.now_edge();
    if (clock_.posedge() && e.emitting && out.valid.read() && out.ready.read())
        beat_moved(lane, e, c);
    if (!e.emitting && !next_row(lane, e, c)) return;
    drive(e, c);
    next_trigger();  // the next clock edge
}

void RectifierCycle::beat_moved(Lane& lane, Emitter& e, std::uint64_t c) {
    const auto w = static_cast<std::uint64_t>(width_);
    if (++e.x < width_) return;
    const std::uint64_t first = c - w;
    if (first > e.offered)
        stats_.stall(basename(), "feature_extractor", pl_.at(first) - pl_.at(e.offered));
    if (e.y == 0) activity_.add(pl_.at(std::max(first, e.offered)), pl_.at(c));
    e.emitting = false;
    row_sent(lane, *e.job, e.y);
    if (++e.y == height_) {
        image_sent(lane, *e.job, pl_.at(e.image_start), pl_.at(c));
        e.job.reset();
    }
}

bool RectifierCycle::next_row(Lane& lane, Emitter& e, std::uint64_t c) {
    StreamWires& out = e.wires;
    if (!e.job) {
        if (lane.jobs.empty()) {
            out.valid.write(false);
            e.valid.set(0, pl_.at(c));
            next_trigger(lane.changed);
            return false;
        }
        e.job = lane.jobs.front();
        e.y = 0;
        lane.frame.set(static_cast<std::uint64_t>(e.job->frame), pl_.at(c));
    }
    // Woken between edges, a row can only start at the next one.
    if (sc_core::sc_time_stamp() != pl_.at(c)) {
        next_trigger();
        return false;
    }
    const Job& job = *e.job;
    if (!source_rows_loaded(job, e.y) || !lut_row_loaded(lane, job, e.y)) {
        if (!e.lut_waiting && source_rows_loaded(job, e.y)) {
            e.lut_waiting = true;
            e.lut_from = c;
        }
        out.valid.write(false);
        e.valid.set(0, pl_.at(c));
        next_trigger(lane.changed);
        return false;
    }
    if (e.lut_waiting && c > e.lut_from) count_lut_wait(c - e.lut_from);
    e.lut_waiting = false;
    start_row(lane, e, c);
    return true;
}

void RectifierCycle::start_row(Lane& lane, Emitter& e, std::uint64_t cycle) {
    e.offered = cycle;
    if (e.y == 0) e.image_start = cycle;
    lane.line.set(static_cast<std::uint64_t>(e.y), pl_.at(cycle));
    rectify_row(*e.job, e.y, e.row.data());
    // Rows after the first cannot stall: they are counted as they are offered.
    if (e.y > 0) activity_.add(pl_.at(cycle), pl_.at(cycle + static_cast<std::uint64_t>(width_)));
    e.x = 0;
    e.emitting = true;
}

void RectifierCycle::drive(Emitter& e, std::uint64_t c) {
    StreamWires& out = e.wires;
    const Job& job = *e.job;
    out.valid.write(true);
    e.valid.set(1, pl_.at(c));
    out.data.write(e.row[static_cast<std::size_t>(e.x)]);
    out.sof.write(e.y == 0 && e.x == 0);
    out.eol.write(e.x == width_ - 1);
    out.eof.write(e.x == width_ - 1 && e.y == height_ - 1);
    out.frame.write(job.frame);
    out.camera.write(job.camera);
    out.line.write(e.y);
    out.column.write(e.x);
}

}  // namespace binofeat::model
