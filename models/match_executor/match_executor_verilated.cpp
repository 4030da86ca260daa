// The verilated match executors cmake/rtl.cmake builds (Vmatch_executor_<name>), each behind
// VerilatedMatchExecutor. BINOFEAT_VERILATED_MODELS lists them as X(name, cores, latency,
// clear, records, injected).
#include "match_executor/match_executor_verilated.hpp"

#include "common/verilated_clock.hpp"
#include "match_executor_verilated_headers.hpp"  // generated: each model's header
#include "match_executor_verilated_list.hpp"     // generated: BINOFEAT_VERILATED_MODELS

namespace binofeat::model {

namespace {

template <typename Model>
class Verilated : public VerilatedMatchExecutor {
  public:
    Verilated() : clock_("match_executor") {}

    VerilatedMatchOutputs settle(const VerilatedMatchInputs& in) override {
        Model& m = clock_.model();
        m.binocular = in.binocular;
        m.hamming_threshold = in.hamming_threshold;
        m.parallel_tolerance = in.parallel_tolerance;
        m.max_disparity = in.max_disparity;
        m.ratio_percent = in.ratio_percent;
        m.left_right = in.left_right;
        m.frame_valid = in.frame_valid;
        m.frame_left_section = in.frame_left_section;
        m.frame_right_section = in.frame_right_section;
        m.frame_previous_section = in.frame_previous_section;
        m.frame_has_previous = in.frame_has_previous;
        m.frame_left_count = in.frame_left_count;
        m.frame_right_count = in.frame_right_count;
        m.frame_previous_count = in.frame_previous_count;
        for (int i = 0; i < 5; ++i) {
            m.rl_read_record[i] = in.rl_record[static_cast<std::size_t>(i)];
            m.rr_read_record[i] = in.rr_record[static_cast<std::size_t>(i)];
            m.rp_read_record[i] = in.rp_record[static_cast<std::size_t>(i)];
        }
        m.tx_ready = in.tx_ready;
        clock_.settle();
        VerilatedMatchOutputs out;
        out.frame_take = m.frame_take;
        out.release_previous = m.release_previous;
        out.release_previous_section = m.release_previous_section;
        out.release_right = m.release_right;
        out.release_right_section = m.release_right_section;
        out.rl = {static_cast<bool>(m.rl_read_enable), m.rl_read_section, m.rl_read_index};
        out.rr = {static_cast<bool>(m.rr_read_enable), m.rr_read_section, m.rr_read_index};
        out.rp = {static_cast<bool>(m.rp_read_enable), m.rp_read_section, m.rp_read_index};
        out.tx_valid = m.tx_valid;
        out.tx_end_of_frame = m.tx_end_of_frame;
        out.tx_data = m.tx_data;
        out.fsm_state = m.fsm_state;
        return out;
    }
    void edge() override { clock_.edge(); }
    void trace(const std::string& vcd_path) override { clock_.trace(vcd_path); }
    void dump(std::uint64_t ps) override { clock_.dump(ps); }

  private:
    VerilatedClock<Model> clock_;
};

}  // namespace

std::unique_ptr<VerilatedMatchExecutor> make_verilated_match_executor(
    const VerilatedMatchParameters& p) {
#define X(name, cores, latency, clear, records, injected)                        \
    if (VerilatedMatchParameters{cores, latency, clear, records, injected} == p) \
        return std::make_unique<Verilated<Vmatch_executor_##name>>();
    BINOFEAT_VERILATED_MODELS
#undef X
    return nullptr;
}

}  // namespace binofeat::model
