// The verilated match executor (rtl/match_executor/, Verilator's C++ model of the RTL) behind
// one interface, whichever synthesis parameters it was verilated with: the co-simulation's
// wrapper (match_executor_rtl.hpp) drives its ports one PL clock cycle at a time. The models
// are built by cmake/rtl.cmake, one per set of parameters; without Verilator there is none.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algorithm/feature.hpp"

namespace binofeat::model {

// The ports of rtl/match_executor/match_executor.sv, as the wrapper sets and reads them.
struct VerilatedMatchInputs {
    bool binocular = true;
    std::uint32_t hamming_threshold = 0, parallel_tolerance = 0, max_disparity = 0,
                  ratio_percent = 0, left_right = 0;
    bool frame_valid = false, frame_has_previous = false;
    std::uint32_t frame_left_section = 0, frame_right_section = 0, frame_previous_section = 0;
    std::uint32_t frame_left_count = 0, frame_right_count = 0, frame_previous_count = 0;
    // The records the three read ports addressed in the previous cycle (block RAM: one cycle).
    std::array<std::uint32_t, 5> rl_record{}, rr_record{}, rp_record{};
    bool tx_ready = false;
};

struct VerilatedMatchOutputs {
    bool frame_take = false;
    bool release_previous = false, release_right = false;
    std::uint32_t release_previous_section = 0, release_right_section = 0;
    struct Read {
        bool enable = false;
        std::uint32_t section = 0, index = 0;
    } rl, rr, rp;
    bool tx_valid = false, tx_end_of_frame = false;
    std::uint64_t tx_data = 0;
    std::uint32_t fsm_state = 0;  // IDLE 0, LOAD 1, RUNNING 2, TRANSPORT 3, CLEAR 4
};

// The synthesis parameters a model was verilated with.
struct VerilatedMatchParameters {
    int cores = 8, core_latency = 2, clear_cycles = 1, section_records = 1024;
    bool injected_stage = false;  // -DBINOFEAT_INJECT_EXTRA_STAGE: one more distance register
    // The records' x and y: the RTL's are the paper's 10 bits (no parameter of rtl/).
    int coordinate_bits = kPaperCoordinateBits;
    bool operator==(const VerilatedMatchParameters& o) const {
        return cores == o.cores && core_latency == o.core_latency &&
               clear_cycles == o.clear_cycles && section_records == o.section_records &&
               injected_stage == o.injected_stage && coordinate_bits == o.coordinate_bits;
    }
};

class VerilatedMatchExecutor {
  public:
    virtual ~VerilatedMatchExecutor() = default;
    // This cycle's inputs; the combinational outputs settle (clock low).
    virtual VerilatedMatchOutputs settle(const VerilatedMatchInputs& in) = 0;
    // The rising edge: the registers take this cycle's inputs (those of the last settle).
    virtual void edge() = 0;
    // Traces the model's own signals into `vcd_path` (Verilator's VCD writer), time in ps; the
    // file is complete when the model is destroyed.
    virtual void trace(const std::string& vcd_path) = 0;
    // Dumps the traced signals at `ps`: a cycle's settled values, before its edge.
    virtual void dump(std::uint64_t ps) = 0;
};

// The parameters of every model this build has (none when Verilator was missing at build time;
// match_executor_verilated_list.cpp, no Verilator needed).
std::vector<VerilatedMatchParameters> verilated_match_models();
// "" if this build has a model with `p`, else the one-line reason.
std::string verilated_match_problem(const VerilatedMatchParameters& p);

// The verilated model with these parameters (nullptr if there is none).
std::unique_ptr<VerilatedMatchExecutor> make_verilated_match_executor(
    const VerilatedMatchParameters& p);

// The 148-bit record of the RTL as 32-bit words, least significant first: descriptor (pair 0
// the most significant bit) at [147:20], x at [19:10], y at [9:0].
inline std::array<std::uint32_t, 5> rtl_record_words(const Feature& f) {
    std::array<std::uint32_t, 5> w{};
    auto put = [&w](int bit, std::uint64_t value, int bits) {
        for (int i = 0; i < bits; ++i)
            if ((value >> i) & 1u) w[(bit + i) / 32] |= 1u << ((bit + i) % 32);
    };
    put(0, static_cast<std::uint64_t>(f.y), 10);
    put(10, static_cast<std::uint64_t>(f.x), 10);
    put(20, f.descriptor.lo, 64);
    put(84, f.descriptor.hi, 64);
    return w;
}

}  // namespace binofeat::model
