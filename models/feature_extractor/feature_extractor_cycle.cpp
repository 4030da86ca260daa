#include "feature_extractor/feature_extractor_cycle.hpp"

#include <cstring>

namespace binofeat::model {

FeatureExtractorCycle::FeatureExtractorCycle(sc_core::sc_module_name name,
                                             const FeatureExtractorConfig& cfg, int width,
                                             int height, const ExtractorParams& algorithm,
                                             const Clock& pl, const ClockTick& clock,
                                             std::vector<StreamWires*> inputs, MultiBuffer& mb,
                                             Stats& stats, Tracer& tracer)
    : sc_module(name),
      fe2mb("fe2mb"),
      cfg_(cfg),
      width_(width),
      pl_(pl),
      clock_(clock),
      mb_(mb),
      stats_(stats),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))) {
    SC_HAS_PROCESS(FeatureExtractorCycle);
    const int lanes = static_cast<int>(inputs.size());
    for (int l = 0; l < lanes; ++l) {
        auto lane = std::make_unique<Lane>(width, height, algorithm);
        const std::string suffix = lanes == 1 ? "" : (l ? "_R" : "_L");
        lane->in = inputs[static_cast<std::size_t>(l)];
        lane->row.resize(static_cast<std::size_t>(width));
        lane->beat_cycle.resize(static_cast<std::size_t>(width));
        lane->line = tracer.probe(basename(), "line" + suffix, line_probe_bits(height));
        lane->frame = tracer.probe(basename(), "frame" + suffix, 16);
        lane->keypoints = tracer.probe(basename(), "keypoints" + suffix, 16);
        lane->stall = tracer.probe(basename(), "stall" + suffix, 1);
        lane->ready = tracer.probe(basename(), "tready" + suffix, 1);
        StreamWires& w = *lane->in;
        lanes_.push_back(std::move(lane));
        if (l == 0) {
            SC_METHOD(step_0);
        } else {
            SC_METHOD(step_1);
        }
        // The clock, and the inputs the ready logic looks at within a cycle.
        sensitive << clock.posedge_event() << w.valid << w.sof << w.column << w.line
                  << mb.changed_event();
        dont_initialize();
    }
}

void FeatureExtractorCycle::step(int l) {
    Lane& lane = *lanes_[static_cast<std::size_t>(l)];
    StreamWires& in = *lane.in;
    const std::uint64_t c = pl_.now_edge();
    const auto w = static_cast<std::uint64_t>(width_);
    if (clock_.posedge()) {
        if (in.valid.read() && in.ready.read()) {  // a beat moved in cycle c - 1
            const std::uint64_t at = c - 1;
            const int x = in.column.read();
            if (x == 0) {
                lane.row_start = at;
                lane.line.set(static_cast<std::uint64_t>(in.line.read()), pl_.at(at));
                activity_.add(pl_.at(at), pl_.at(at + w));
            }
            if (in.sof.read()) lane.image_start = at;
            lane.row[static_cast<std::size_t>(x)] = static_cast<std::uint8_t>(in.data.read());
            lane.beat_cycle[static_cast<std::size_t>(x)] = at;
            if (in.eol.read()) {
                lane.found.clear();
                lane.extractor.push_row(lane.row.data(), lane.found);
                // A key point at (x, y) leaves `pipeline_cycles` after the beat of pixel
                // (x + reach, y + reach), the last its windows need (this row is row y + reach).
                const auto pipe = static_cast<std::uint64_t>(cfg_.pipeline_cycles);
                const int reach = Extractor::emit_delay_rows();
                for (const Feature& f : lane.found) {
                    const std::uint64_t completing =
                        lane.beat_cycle[static_cast<std::size_t>(f.x + reach)];
                    lane.out.push_back({completing + pipe, lane.section, false, f});
                }
                if (in.eof.read()) {
                    const std::uint64_t end = c + pipe;
                    lane.out.push_back({end, lane.section, true, {}});
                    activity_.add(pl_.at(c), pl_.at(end));
                    stats_.stage(basename(), in.frame.read(), pl_.at(lane.image_start), pl_.at(end),
                                 in.camera.read());
                    lane.in_image = false;
                }
            }
        }
        // The write port: every record due by this cycle.
        while (!lane.out.empty() && lane.out.front().cycle <= c) {
            const Out o = lane.out.front();
            lane.out.pop_front();
            if (o.close) {
                close_section(fe2mb, mb_, o.section, lane.offered);
            } else if (write_record(fe2mb, mb_, o.section, lane.offered, o.f,
                                    mb_.section_records())) {
                lane.keypoint_count++;
                lane.keypoints.set(lane.keypoint_count, pl_.at(c));
            }
        }
    }
    // TREADY for this cycle: inside an image always; at its first beat once a section is free.
    // Woken between edges (a section freed by the processor's clock domain), the extractor takes
    // the section at once but is ready only from the next edge.
    const bool at_edge = sc_core::sc_time_stamp() == pl_.at(c);
    bool ready = lane.in_image && (at_edge || in.ready.read());
    if (!lane.in_image && in.valid.read() && in.sof.read()) {
        if (!lane.waiting) {
            lane.waiting = true;
            lane.wait_from = c;
            lane.stall.set(1, pl_.at(c));
        }
        const int s = mb_.try_acquire(in.frame.read(), in.camera.read());
        if (s >= 0) {
            lane.section = s;
            lane.in_image = true;
            lane.waiting = false;
            lane.stall.set(0, sc_core::sc_time_stamp());
            stats_.stall(basename(), "multi_buffer",
                         sc_core::sc_time_stamp() - pl_.at(lane.wait_from));
            lane.frame.set(static_cast<std::uint64_t>(in.frame.read()), sc_core::sc_time_stamp());
            ready = at_edge;
        }
    }
    in.ready.write(ready);
    if (ready != lane.ready_value) {
        lane.ready_value = ready;
        lane.ready.set(ready ? 1 : 0, pl_.at(c));
    }
}

}  // namespace binofeat::model
