#include "feature_extractor/feature_extractor.hpp"

#include <cstring>

namespace binofeat::model {

FeatureExtractor::FeatureExtractor(sc_core::sc_module_name name, const FeatureExtractorConfig& cfg,
                                   int width, int height, const ExtractorParams& algorithm,
                                   const Clock& pl, MultiBuffer& mb, Stats& stats, Tracer& tracer,
                                   FeatureExtractorShadowSides* shadow)
    : sc_module(name),
      fe2mb("fe2mb"),
      cfg_(cfg),
      width_(width),
      pl_(pl),
      mb_(mb),
      stats_(stats),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))),
      shadow_(shadow) {
    const int lanes = cfg.count;
    for (int l = 0; l < lanes; ++l) {
        auto lane = std::make_unique<Lane>(width, height, algorithm);
        const std::string suffix = lanes == 1 ? "" : (l ? "_R" : "_L");
        lane->in = std::make_unique<StreamTargetSocket<FeatureExtractor>>(
            ("rect2fe" + suffix).c_str(), this, &FeatureExtractor::stream, l);
        lane->row.resize(static_cast<std::size_t>(width));
        lane->line = tracer.probe(basename(), "line" + suffix, line_probe_bits(height));
        lane->frame = tracer.probe(basename(), "frame" + suffix, 16);
        lane->keypoints = tracer.probe(basename(), "keypoints" + suffix, 16);
        lane->stall = tracer.probe(basename(), "stall" + suffix, 1);
        lanes_.push_back(std::move(lane));
    }
    SC_HAS_PROCESS(FeatureExtractor);
    SC_THREAD(output_0);
    if (lanes > 1) SC_THREAD(output_1);
}

void FeatureExtractor::stream(int l, StreamTransfer& t, sc_core::sc_time& delay) {
    Lane& lane = *lanes_[static_cast<std::size_t>(l)];
    if (delay != sc_core::SC_ZERO_TIME) sc_core::wait(delay);
    delay = sc_core::SC_ZERO_TIME;
    if (t.kind != StreamTransfer::Kind::Pixels || t.first_beat < 0 ||
        t.first_beat + static_cast<long>(t.beats) > width_ || (t.sof && t.first_beat != 0) ||
        (!t.sof && lane.section < 0)) {
        t.status = StreamTransfer::Status::Error;
        return;
    }
    if (t.sof) {
        const sc_core::sc_time wait_from = sc_core::sc_time_stamp();
        lane.stall.set(1);
        lane.section = shadow_ ? shadow_->acquire(l, t.frame, t.camera)
                               : mb_.acquire(t.frame, t.camera);  // may stall the stream
        lane.stall.set(0);
        stats_.stall(basename(), "multi_buffer", sc_core::sc_time_stamp() - wait_from);
        lane.frame.set(static_cast<std::uint64_t>(t.frame));
        const auto& frames = stats_.frames();
        const auto k = static_cast<std::size_t>(t.frame);
        lane.extractor.start_image(expected && k < frames.size() && frames[k].camera_frame >= 0
                                       ? expected(t.camera, frames[k].camera_frame)
                                       : nullptr);
    }
    const std::uint64_t first = pl_.now_edge();
    if (t.sof) lane.image_start = first;
    if (t.first_beat == 0) {
        lane.row_start = first;
        lane.line.set(static_cast<std::uint64_t>(t.line), pl_.at(first));
    }
    const unsigned beats = t.beats;
    std::memcpy(lane.row.data() + t.first_beat, t.data, beats);
    activity_.add(pl_.at(first), pl_.at(first + beats));  // recorded as it starts
    pl_.wait_until(first + beats);                        // one beat per clock
    t.status = StreamTransfer::Status::Ok;
    if (!t.eol) return;
    lane.found.clear();
    lane.extractor.push_row(lane.row.data(), lane.found);
    const auto pipe = static_cast<std::uint64_t>(cfg_.pipeline_cycles);
    const auto reach = static_cast<std::uint64_t>(Extractor::emit_delay_rows());
    for (const Feature& f : lane.found) {
        lane.out.push_back({lane.row_start + static_cast<std::uint64_t>(f.x) + reach + pipe,
                            lane.section, false, f});
    }
    if (t.eof) {
        const std::uint64_t end = first + beats + pipe;
        lane.out.push_back({end, lane.section, true, {}});
        // The pipeline drains while the next image may already be entering: counted once.
        activity_.add(pl_.at(first + beats), pl_.at(end));
        stats_.stage(basename(), t.frame, pl_.at(lane.image_start), pl_.at(end), t.camera);
    }
    if (!lane.out.empty()) lane.posted.notify(sc_core::SC_ZERO_TIME);
}

std::uint64_t FeatureExtractor::rows_expected() const {
    std::uint64_t n = 0;
    for (const auto& l : lanes_) n += l->extractor.rows_expected();
    return n;
}

std::uint64_t FeatureExtractor::rows() const {
    std::uint64_t n = 0;
    for (const auto& l : lanes_) n += l->extractor.rows();
    return n;
}

// The record write port: each key point goes to the next slot of its section at its cycle;
// the section is closed with the count of records offered (the slots stop at the capacity).
void FeatureExtractor::output(int l) {
    Lane& lane = *lanes_[static_cast<std::size_t>(l)];
    std::uint32_t offered = 0;
    while (true) {
        while (lane.out.empty()) sc_core::wait(lane.posted);
        Out o = lane.out.front();
        lane.out.pop_front();
        pl_.wait_until(o.cycle);
        if (o.close) {
            close_section(fe2mb, mb_, o.section, offered);
            if (shadow_) shadow_->emitted(l, o.cycle, true, o.f);
        } else if (write_record(fe2mb, mb_, o.section, offered, o.f, mb_.section_records())) {
            lane.keypoints.set(++lane.keypoint_count);
            if (shadow_) shadow_->emitted(l, o.cycle, false, o.f);
        }
    }
}

}  // namespace binofeat::model
