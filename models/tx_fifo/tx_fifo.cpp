#include "tx_fifo.hpp"

namespace binofeat::model {

TxFifo::TxFifo(const char* name, int depth, Stats& stats, Tracer& tracer)
    : sc_core::sc_fifo<TxWord>(name, depth), fill_(stats, basename()), depth_(depth) {
    probe_ = tracer.probe(name, "level", 16);
}

void TxFifo::push(const TxWord& w) {
    write(w);
    ++level_;
    probe_.set(level_);
    fill_.set(static_cast<std::uint64_t>(depth_), level_, sc_core::sc_time_stamp());
}

bool TxFifo::try_push(const TxWord& w) {
    if (!nb_write(w)) return false;
    ++level_;
    probe_.set(level_);
    fill_.set(static_cast<std::uint64_t>(depth_), level_, sc_core::sc_time_stamp());
    return true;
}

TxWord TxFifo::pop() {
    TxWord w = read();
    --level_;
    probe_.set(level_);
    fill_.set(static_cast<std::uint64_t>(depth_), level_, sc_core::sc_time_stamp());
    if (on_pop_) on_pop_();
    return w;
}

}  // namespace binofeat::model
