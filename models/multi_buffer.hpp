// The Multi Buffer: a ring of five sections of key-point records (148 bits: descriptor + 10-bit
// x + 10-bit y). Two are written (current left and right), three are read (RP previous left,
// RL current left, RR current right). Section state is explicit; records beyond a section's
// capacity are dropped and counted. Writes come over fe2mb, reads over mb2me.
#pragma once

#include <tlm_utils/simple_target_socket.h>

#include <systemc>
#include <tlm>
#include <vector>

#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "config.hpp"
#include "io.hpp"

namespace binofeat::model {

constexpr int kSections = 5;

class MultiBuffer : public sc_core::sc_module {
  public:
    enum class State { Free, Writing, Full, Reading };
    tlm_utils::simple_target_socket<MultiBuffer> fe2mb;  // address = section; length 0 closes
    tlm_utils::simple_target_socket<MultiBuffer> mb2me;  // address = section; reads its records

    MultiBuffer(sc_core::sc_module_name name, const SocConfig& cfg, Stats& stats, Tracer& tracer,
                std::vector<ImageFeatures>& written);

    // The extractor's section-free handshake at start of image: blocks until a section is free.
    int acquire(int frame, int camera);
    struct FrameSections {
        int rl = -1, rr = -1, rp = -1;
    };
    // Blocks until frame k's images are complete; RP is frame k-1's left section (-1 for k = 0).
    FrameSections wait_frame(int k);
    void release(int section);
    std::size_t records(int section) const { return sections_[section].records.size(); }

  private:
    struct Section {
        State state = State::Free;
        int frame = -1, camera = -1;
        std::vector<Feature> records;
        std::size_t dropped = 0;
    };
    void write(tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    void read(tlm::tlm_generic_payload& p, sc_core::sc_time& delay);
    int find(int frame, int camera, State s) const;
    void set_state(int s, State st);

    const SocConfig& cfg_;
    Stats& stats_;
    std::vector<ImageFeatures>& written_;
    Section sections_[kSections];
    int next_ = 0;  // ring pointer
    sc_core::sc_event changed_;
    Probe state_[kSections], count_[kSections];
};

}  // namespace binofeat::model
