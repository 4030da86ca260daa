// The verilated feature extractors cmake/rtl.cmake builds (Vfeature_extractor_cosim_<name>),
// each behind VerilatedFeatureExtractor.
#include "feature_extractor/feature_extractor_verilated.hpp"

#include "common/verilated_clock.hpp"
#include "feature_extractor_verilated_headers.hpp"  // generated: each model's header
#include "match_executor_verilated_list.hpp"        // generated: BINOFEAT_VERILATED_FEATURE_...

namespace binofeat::model {

namespace {

template <typename Model>
class Verilated : public VerilatedFeatureExtractor {
  public:
    Verilated() : clock_("feature_extractor") {}
    VerilatedFeatureOutputs settle(bool valid, std::uint8_t pixel, bool first,
                                   std::int64_t threshold) override {
        Model& m = clock_.model();
        m.s_tvalid = valid;
        m.s_tdata = pixel;
        m.s_tuser = first;
        m.s_tlast = 0;
        m.threshold = static_cast<std::uint64_t>(threshold);
        clock_.settle();
        VerilatedFeatureOutputs out;
        out.record_valid = m.record_valid;
        out.image_done = m.image_done;
        if (out.record_valid) {
            const auto bit = [&m](int b) { return (m.record[b / 32] >> (b % 32)) & 1u; };
            for (int b = 0; b < 10; ++b) {
                out.record.y |= static_cast<int>(bit(b)) << b;
                out.record.x |= static_cast<int>(bit(10 + b)) << b;
            }
            for (int i = 0; i < kBriefPairs; ++i)
                if (bit(147 - i)) out.record.descriptor.set_bit(i);
            out.record.scale = static_cast<int>(m.record_scale);
            out.det = static_cast<std::int64_t>(m.record_response);
        }
        return out;
    }
    void edge() override { clock_.edge(); }
    void trace(const std::string& vcd_path) override { clock_.trace(vcd_path); }
    void dump(std::uint64_t ps) override { clock_.dump(ps); }

  private:
    VerilatedClock<Model> clock_;
};

}  // namespace

std::unique_ptr<VerilatedFeatureExtractor> make_verilated_feature_extractor(
    const VerilatedFeatureParameters& p) {
#define X(name, width, height, integral, injected)                          \
    if (VerilatedFeatureParameters{width, height, integral, injected} == p) \
        return std::make_unique<Verilated<Vfeature_extractor_cosim_##name>>();
    BINOFEAT_VERILATED_FEATURE_EXTRACTORS
#undef X
    return nullptr;
}

}  // namespace binofeat::model
