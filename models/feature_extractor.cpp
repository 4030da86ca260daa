#include "feature_extractor.hpp"

#include <cstring>

#include "common/stream.hpp"

namespace binofeat::model {

FeatureExtractor::FeatureExtractor(sc_core::sc_module_name name, const SocConfig& cfg,
                                   const Clock& pl, MultiBuffer& mb, Stats& stats, Tracer& tracer)
    : sc_module(name),
      rect2fe("rect2fe"),
      fe2mb("fe2mb"),
      cfg_(cfg),
      pl_(pl),
      mb_(mb),
      stats_(stats),
      extractor_(cfg.width, cfg.height, cfg.algo.extractor),
      row_(static_cast<std::size_t>(cfg.width)),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))) {
    rect2fe.register_b_transport(this, &FeatureExtractor::stream);
    line_ = tracer.probe(basename(), "line", 11);
    frame_ = tracer.probe(basename(), "frame", 16);
    keypoints_ = tracer.probe(basename(), "keypoints", 16);
    stall_ = tracer.probe(basename(), "stall", 1);
    SC_HAS_PROCESS(FeatureExtractor);
    SC_THREAD(output);
}

void FeatureExtractor::stream(tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
    auto* ext = p.get_extension<StreamExt>();
    if (delay != sc_core::SC_ZERO_TIME) sc_core::wait(delay);
    delay = sc_core::SC_ZERO_TIME;
    if (ext == nullptr) {
        p.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
        return;
    }
    if (ext->sof) {
        const sc_core::sc_time wait_from = sc_core::sc_time_stamp();
        stall_.set(1);
        section_ = mb_.acquire(ext->frame, ext->camera);  // may stall the stream
        stall_.set(0);
        stats_.stall(basename(), "multi_buffer", sc_core::sc_time_stamp() - wait_from);
        frame_.set(static_cast<std::uint64_t>(ext->frame));
    }
    const std::uint64_t first = pl_.now_edge();
    if (ext->sof) image_start_ = first;
    if (ext->first_beat == 0) {
        row_start_ = first;
        line_.set(static_cast<std::uint64_t>(ext->line), pl_.at(first));
    }
    const unsigned beats = p.get_data_length();
    std::memcpy(row_.data() + ext->first_beat, p.get_data_ptr(), beats);
    activity_.add(pl_.at(first), pl_.at(first + beats));  // recorded as it starts
    pl_.wait_until(first + beats);                        // one beat per clock
    p.set_response_status(tlm::TLM_OK_RESPONSE);
    if (!ext->eol) return;
    found_.clear();
    extractor_.push_row(row_.data(), found_);
    const auto pipe = static_cast<std::uint64_t>(cfg_.fe.pipeline_cycles);
    const auto reach = static_cast<std::uint64_t>(Extractor::emit_delay_rows());
    for (const Feature& f : found_) {
        out_.push_back(
            {row_start_ + static_cast<std::uint64_t>(f.x) + reach + pipe, section_, false, f});
    }
    if (ext->eof) {
        const std::uint64_t end = first + beats + pipe;
        out_.push_back({end, section_, true, {}});
        // The pipeline drains while the next image may already be entering: counted once.
        activity_.add(pl_.at(first + beats), pl_.at(end));
        stats_.stage(basename(), ext->frame, pl_.at(image_start_), pl_.at(end), ext->camera);
    }
    if (!out_.empty()) posted_.notify(sc_core::SC_ZERO_TIME);
}

void FeatureExtractor::output() {
    while (true) {
        while (out_.empty()) sc_core::wait(posted_);
        Out o = out_.front();
        out_.pop_front();
        pl_.wait_until(o.cycle);
        tlm::tlm_generic_payload p;
        p.set_command(tlm::TLM_WRITE_COMMAND);
        p.set_address(static_cast<std::uint64_t>(o.section));
        p.set_data_ptr(reinterpret_cast<unsigned char*>(&o.f));
        p.set_data_length(o.close ? 0 : static_cast<unsigned>(sizeof(Feature)));
        p.set_streaming_width(p.get_data_length());
        p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        sc_core::sc_time d = sc_core::SC_ZERO_TIME;
        fe2mb->b_transport(p, d);
        if (!o.close) keypoints_.set(++keypoint_count_);
    }
}

}  // namespace binofeat::model
