#include "rectifier/rectifier.hpp"

#include <algorithm>

namespace binofeat::model {

Rectifier::Rectifier(sc_core::sc_module_name name, const RectifierConfig& cfg, int width,
                     int height, int cameras, int lanes, const AxiPort& port, const Clock& pl,
                     const AddressMap& map, FrameBuffers& buffers, const RectifyMap* maps[2],
                     Stats& stats, Tracer& tracer)
    : RectifierBase(name, cfg, width, height, cameras, port, pl, map, buffers, maps, stats,
                    tracer) {
    for (int l = 0; l < lanes; ++l) {
        const std::string suffix = lane_suffix(l, lanes);
        rect2fe_.push_back(std::make_unique<StreamInitiatorSocket>(("rect2fe" + suffix).c_str()));
        add_lane(suffix);
    }
    SC_HAS_PROCESS(Rectifier);
    for (int l = 0; l < lanes; ++l) {
        start_read_engines(l);
        if (l == 0) {
            SC_THREAD(writer_0);
        } else {
            SC_THREAD(writer_1);
        }
    }
}

void Rectifier::writer(int l) {
    Lane& lane = this->lane(l);
    StreamInitiatorSocket& out = rect2fe(l);
    std::vector<std::uint8_t> row(static_cast<std::size_t>(width_));
    std::uint64_t next_cycle = 0;
    while (true) {
        while (lane.jobs.empty()) sc_core::wait(lane.changed);
        std::shared_ptr<Job> job = lane.jobs.front();
        sc_core::sc_time image_start;
        lane.frame.set(static_cast<std::uint64_t>(job->frame));
        for (int y = 0; y < height_; ++y) {
            wait_for_row(lane, *job, y);
            next_cycle = std::max(next_cycle, pl_.now_edge());
            pl_.wait_until(next_cycle);
            if (y == 0) image_start = sc_core::sc_time_stamp();
            lane.line.set(static_cast<std::uint64_t>(y));
            rectify_row(*job, y, row.data());
            send_row(out, *job, y, row.data());
            next_cycle = pl_.now_edge();
            row_sent(lane, *job, y);
        }
        image_sent(lane, *job, image_start, sc_core::sc_time_stamp());
    }
}

void Rectifier::wait_for_row(Lane& lane, const Job& job, int y) {
    while (!source_rows_loaded(job, y)) sc_core::wait(lane.changed);
    // The row's source data is there; its LUT entries may not be yet.
    const sc_core::sc_time lut_from = sc_core::sc_time_stamp();
    while (!lut_row_loaded(lane, job, y)) sc_core::wait(lane.changed);
    if (sc_core::sc_time_stamp() > lut_from)
        count_lut_wait(stats_.cycles(sc_core::sc_time_stamp() - lut_from));
}

void Rectifier::send_row(StreamInitiatorSocket& out, const Job& job, int y, std::uint8_t* row) {
    const std::string name = basename();
    StreamTransfer t;
    t.data = row;
    t.beats = static_cast<unsigned>(width_);
    t.frame = job.frame;
    t.camera = job.camera;
    t.line = y;
    t.first_beat = 0;
    t.sof = y == 0;
    t.eol = true;
    t.eof = y == height_ - 1;
    t.beat_period = pl_.period();
    const sc_core::sc_time beats = pl_.period() * static_cast<double>(width_);
    sc_core::sc_time d = sc_core::SC_ZERO_TIME;
    const sc_core::sc_time offered = sc_core::sc_time_stamp();
    // Only the first beat of an image can stall (the extractor waits for a section): other rows
    // are recorded as they start.
    if (!t.sof) activity_.add(offered, offered + beats);
    out->b_transport(t, d);  // returns when the extractor has taken the beats
    if (!t.ok()) SC_REPORT_ERROR(name.c_str(), "the extractor refused a stream transfer");
    // The beats went one per cycle, after any stall of the extractor's input.
    const sc_core::sc_time taken = sc_core::sc_time_stamp() - beats;
    if (taken > offered) stats_.stall(name, "feature_extractor", taken - offered);
    if (t.sof) activity_.add(std::max(taken, offered), sc_core::sc_time_stamp());
}

}  // namespace binofeat::model
