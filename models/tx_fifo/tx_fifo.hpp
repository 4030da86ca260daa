// The Tx FIFO between the match executor and the DMA: 64-bit result words and the end-of-frame
// marker (TLAST), `tx_fifo.depth` words deep. A push into a full FIFO waits (the match executor's
// TRANSPORT state stalls); the DMA pops a word as it forms its bursts. Its fill level is traced
// and reported as a buffer (docs/timing.md).
#pragma once

#include <functional>
#include <ostream>
#include <systemc>

#include "common/stats.hpp"
#include "common/tracer.hpp"

namespace binofeat::model {

// A Tx FIFO word: a packed result, or the end-of-frame marker (TLAST).
struct TxWord {
    std::uint64_t word = 0;
    int frame = 0;
    bool eof = false;
};
inline std::ostream& operator<<(std::ostream& os, const TxWord& w) {
    return os << w.word;
}

class TxFifo : public sc_core::sc_fifo<TxWord> {
  public:
    TxFifo(const char* name, int depth, Stats& stats, Tracer& tracer);
    void push(const TxWord& w);      // blocking
    bool try_push(const TxWord& w);  // false if full (the cycle-level twin)
    TxWord pop();                    // blocking
    // Called after every pop, in its delta (the RTL co-simulation keeps its TLM reference's
    // copy of the FIFO draining with this one).
    void on_pop(std::function<void()> f) { on_pop_ = std::move(f); }
    // Words in the FIFO, as traced and reported (the block's own count).
    std::uint64_t level() const { return level_; }

  private:
    Stats::Level fill_;
    int depth_;
    std::uint64_t level_ = 0;
    Probe probe_;
    std::function<void()> on_pop_;
};

}  // namespace binofeat::model
