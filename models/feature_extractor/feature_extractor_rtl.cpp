#include "feature_extractor/feature_extractor_rtl.hpp"

#include <cmath>
#include <cstring>

#include "algorithm/kernels.hpp"

namespace binofeat::model {

namespace {

std::uint64_t picoseconds(const sc_core::sc_time& t) {
    return static_cast<std::uint64_t>(t.to_seconds() * 1e12 + 0.5);
}

// A record as one event value: its coordinates, descriptor, scale and response, mixed.
std::uint64_t record_value(const Feature& f) {
    std::uint64_t response = 0;
    std::memcpy(&response, &f.response, sizeof response);
    return f.descriptor.lo ^ (f.descriptor.hi << 1 | f.descriptor.hi >> 63) ^
           (static_cast<std::uint64_t>(f.x) << 20 | static_cast<std::uint64_t>(f.y)) ^
           static_cast<std::uint64_t>(f.scale) << 40 ^ (response << 7 | response >> 57);
}

}  // namespace

FeatureExtractorRtl::FeatureExtractorRtl(
    sc_core::sc_module_name name, const FeatureExtractorConfig& cfg, int width, int height,
    const ExtractorParams& algorithm,
    std::vector<std::unique_ptr<VerilatedFeatureExtractor>> models, const Clock& pl,
    const ClockTick& clock, MultiBuffer& mb, Stats& stats, Tracer& tracer)
    : sc_module(name),
      fe2mb("fe2mb"),
      width_(width),
      threshold_(fixed_constants(algorithm).threshold_q),
      det_frac_bits_(fixed_constants(algorithm).det_frac_bits),
      pl_(pl),
      clock_(clock),
      mb_(mb),
      stats_(stats),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))),
      reference_stats_(pl.period()),
      reference_fe2mb_("reference_fe2mb") {
    SC_HAS_PROCESS(FeatureExtractorRtl);
    const int lanes = cfg.count;
    FeatureExtractorShadowSides* sides = this;
    reference_ =
        std::make_unique<FeatureExtractor>("tlm_reference", cfg, width, height, algorithm, pl, mb,
                                           reference_stats_, reference_tracer_, sides);
    reference_->fe2mb.bind(reference_fe2mb_);
    reference_fe2mb_.register_b_transport(this, &FeatureExtractorRtl::reference_write);
    for (int l = 0; l < lanes; ++l) {
        auto lane = std::make_unique<Lane>();
        const std::string suffix = lanes == 1 ? "" : (l ? "_R" : "_L");
        lane->in = std::make_unique<StreamTargetSocket<FeatureExtractorRtl>>(
            ("rect2fe" + suffix).c_str(), this, &FeatureExtractorRtl::stream, l);
        lane->to_reference =
            std::make_unique<StreamInitiatorSocket>(("reference_rect2fe" + suffix).c_str());
        lane->to_reference->bind(reference_->rect2fe(l));
        lane->model = std::move(models[static_cast<std::size_t>(l)]);
        lane->line = tracer.probe(basename(), "line" + suffix, line_probe_bits(height));
        lane->frame = tracer.probe(basename(), "frame" + suffix, 16);
        lane->keypoints = tracer.probe(basename(), "keypoints" + suffix, 16);
        lane->stall = tracer.probe(basename(), "stall" + suffix, 1);
        lanes_.push_back(std::move(lane));
        if (l == 0) {
            SC_METHOD(step_0);
        } else {
            SC_METHOD(step_1);
        }
        sensitive << clock_.posedge_event();
        dont_initialize();
    }
}

// The stream side: an image's first transfer waits for a free section; the beats enter the RTL
// one per cycle from the cycle the transfer starts; the reference takes the same transfer, and
// its return (one beat per clock) is this transfer's.
void FeatureExtractorRtl::stream(int l, StreamTransfer& t, sc_core::sc_time& delay) {
    Lane& lane = *lanes_[static_cast<std::size_t>(l)];
    if (delay != sc_core::SC_ZERO_TIME) sc_core::wait(delay);
    delay = sc_core::SC_ZERO_TIME;
    if (t.kind != StreamTransfer::Kind::Pixels || t.first_beat < 0 ||
        t.first_beat + static_cast<long>(t.beats) > width_ || (t.sof && t.first_beat != 0) ||
        (!t.sof && lane.images.empty())) {
        t.status = StreamTransfer::Status::Error;
        return;
    }
    if (t.sof) {
        const sc_core::sc_time wait_from = sc_core::sc_time_stamp();
        lane.stall.set(1);
        const int section = mb_.acquire(t.frame, t.camera);
        lane.stall.set(0);
        stats_.stall(basename(), "multi_buffer", sc_core::sc_time_stamp() - wait_from);
        lane.frame.set(static_cast<std::uint64_t>(t.frame));
        lane.images.push_back({section, t.frame, t.camera, pl_.now_edge(), 0});
    }
    const std::uint64_t first = pl_.now_edge();
    if (t.first_beat == 0) lane.line.set(static_cast<std::uint64_t>(t.line), pl_.at(first));
    for (unsigned i = 0; i < t.beats; ++i)
        lane.beats.push_back({first + i, t.data[i], t.sof && i == 0});
    if (t.beats > 0) lane.images.back().last_beat = first + t.beats - 1;
    activity_.add(pl_.at(first), pl_.at(first + t.beats));
    if (t.eol) ++rows_;
    lane.posted.notify(sc_core::SC_ZERO_TIME);  // a beat for this very cycle: evaluate again
    StreamTransfer copy = t;
    sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
    (*lane.to_reference)->b_transport(copy, zero);  // waits until first + beats
    t.status = copy.status;
}

int FeatureExtractorRtl::acquire(int lane, int frame, int) {
    Lane& l = *lanes_[static_cast<std::size_t>(lane)];
    l.reference_frames.push_back(frame);
    return l.images.back().section;
}

void FeatureExtractorRtl::emitted(int lane, std::uint64_t cycle, bool close, const Feature& f) {
    Lane& l = *lanes_[static_cast<std::size_t>(lane)];
    const int frame = l.reference_frames.empty() ? -1 : l.reference_frames.front();
    if (close) {
        l.comparison.tlm({frame, CosimEvent::Kind::End, 0, cycle});
        if (!l.reference_frames.empty()) l.reference_frames.pop_front();
    } else {
        l.comparison.tlm({frame, CosimEvent::Kind::Word, record_value(f), cycle});
    }
}

// One cycle of a lane: the previous cycle's edge, then this cycle's beat (if it has one) and
// what the RTL's registers say: a record to write, an image done.
void FeatureExtractorRtl::step(int l) {
    Lane& lane = *lanes_[static_cast<std::size_t>(l)];
    const std::uint64_t c = pl_.now_edge();
    if (pl_.at(c) != sc_core::sc_time_stamp()) {
        next_trigger(clock_.posedge_event());
        return;
    }
    if (!lane.evaluated || c != lane.cycle) {
        if (lane.evaluated) {
            flush(lane);
            lane.model->dump(picoseconds(pl_.at(lane.cycle)));
            lane.model->edge();
            if (!lane.beats.empty() && lane.beats.front().cycle == lane.cycle)
                lane.beats.pop_front();
        }
        if (!lane.beats.empty() && lane.beats.front().cycle < c)
            SC_REPORT_ERROR(name(), "a beat's cycle passed before the RTL took it");
        lane.cycle = c;
        lane.evaluated = true;
        lane.acted = false;
    }
    const bool valid = !lane.beats.empty() && lane.beats.front().cycle == c;
    VerilatedFeatureOutputs out = lane.model->settle(valid, valid ? lane.beats.front().pixel : 0,
                                                     valid && lane.beats.front().first, threshold_);
    out.record.response = std::ldexp(static_cast<double>(out.det), -det_frac_bits_);
    // The outputs are registers: what they say is known at the cycle's first evaluation.
    if (!lane.acted) {
        lane.acted = true;
        if (out.record_valid || out.image_done) {
            if (lane.images.empty()) {
                SC_REPORT_ERROR(name(), "the RTL emitted outside an image");
            } else {
                const Image image = lane.images.front();
                if (out.record_valid && write_record(fe2mb, mb_, image.section, lane.offered,
                                                     out.record, mb_.section_records())) {
                    lane.keypoints.set(++lane.keypoint_count, pl_.at(c));
                    lane.cycle_events.push_back(
                        {image.frame, CosimEvent::Kind::Word, record_value(out.record), c});
                }
                if (out.image_done) {
                    close_section(fe2mb, mb_, image.section, lane.offered);
                    lane.cycle_events.push_back({image.frame, CosimEvent::Kind::End, 0, c});
                    activity_.add(pl_.at(image.last_beat + 1), pl_.at(c));
                    stats_.stage(basename(), image.frame, pl_.at(image.start), pl_.at(c),
                                 image.camera);
                    lane.images.pop_front();
                }
            }
        }
    }
    next_trigger(clock_.posedge_event() | lane.posted);
}

void FeatureExtractorRtl::flush(Lane& lane) {
    for (const CosimEvent& e : lane.cycle_events) lane.comparison.rtl(e);
    lane.cycle_events.clear();
}

// The reference's writes go nowhere (its records and closes are reported by emitted()).
void FeatureExtractorRtl::reference_write(tlm::tlm_generic_payload& p, sc_core::sc_time&) {
    p.set_response_status(tlm::TLM_OK_RESPONSE);
}

void FeatureExtractorRtl::end_of_simulation() {
    for (auto& lane : lanes_) {
        flush(*lane);
        lane->comparison.finish(pl_.now_edge());
    }
}

nlohmann::ordered_json FeatureExtractorRtl::cosim_json() const {
    std::vector<const CosimComparison*> parts;
    for (const auto& lane : lanes_) parts.push_back(&lane->comparison);
    return CosimComparison::merged(parts);
}

bool FeatureExtractorRtl::trace_rtl(const std::string& vcd_path) {
    if (lanes_.size() == 1) {
        lanes_[0]->model->trace(vcd_path);
        return true;
    }
    const std::string stem = vcd_path.substr(0, vcd_path.size() - 4);  // ".vcd"
    lanes_[0]->model->trace(stem + "_L.vcd");
    lanes_[1]->model->trace(stem + "_R.vcd");
    return true;
}

}  // namespace binofeat::model
