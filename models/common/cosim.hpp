// The co-simulation's comparison of a block's RTL with its TLM model in one run (docs/rtl.md):
// the RTL drives the SoC, the TLM model runs beside it as a shadow on the same inputs, and both
// report their events (a frame's start, each output word, a frame's end) with the cycle each
// happened in. The i-th event of one is paired with the i-th of the other; the comparison keeps
// the largest difference in cycles and the first pair that differs in cycle, kind or value.
#pragma once

#include <cstdint>
#include <deque>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace binofeat::model {

struct CosimEvent {
    enum class Kind { Start, Word, End };
    int frame = 0;
    Kind kind = Kind::Word;
    std::uint64_t value = 0;  // the word (0 for a start)
    std::uint64_t cycle = 0;  // in the block's clock domain
};

class CosimComparison {
  public:
    void rtl(const CosimEvent& e);
    void tlm(const CosimEvent& e);
    // The run stopped in `cycle`: what one side reported in that cycle and the other not is
    // what the stop cut (the kernel stops within the cycle's deltas), not a difference.
    void finish(std::uint64_t cycle);
    // {frames_compared, events_compared, max_cycle_difference, first_difference (a line, or
    // null), unmatched_events (reported by one side only, before the last cycle)}.
    nlohmann::ordered_json json() const;
    std::uint64_t max_cycle_difference() const { return max_difference_; }
    // Several comparisons (a block's lanes) as one: the counts added, the largest difference,
    // the first difference of the first lane that has one (named by its lane when there are
    // several).
    static nlohmann::ordered_json merged(const std::vector<const CosimComparison*>& parts);

  private:
    void pair();

    std::deque<CosimEvent> rtl_, tlm_;
    std::uint64_t frames_ = 0, events_ = 0, max_difference_ = 0;
    std::string first_difference_;
    std::uint64_t index_in_frame_ = 0;
};

}  // namespace binofeat::model
