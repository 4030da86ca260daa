// AXI-Stream over TLM-2.0: one transaction carries a line (default mode) or a single beat
// (cycle-stepped check mode). The extension carries what the stream's side-band signals would:
// start of frame (TUSER), end of line (TLAST), and when the beats are valid.
#pragma once

#include <cstdint>
#include <systemc>
#include <tlm>

namespace binofeat::model {

struct StreamExt : tlm::tlm_extension<StreamExt> {
    int frame = 0;                 // processed-frame (or camera-frame) index
    int camera = 0;                // 0 left, 1 right
    int line = 0;                  // row of the first beat
    int first_beat = 0;            // column of the first beat
    bool sof = false;              // first beat is the first pixel of a frame
    bool eol = false;              // last beat is the last pixel of its line
    bool eof = false;              // last beat is the last pixel of the frame
    sc_core::sc_time beat_period;  // beats are valid back to back, one per period, from now
    bool wanted = true;            // target's reply on the SOF beat: false if it drops the frame

    tlm_extension_base* clone() const override { return new StreamExt(*this); }
    void copy_from(const tlm_extension_base& other) override {
        *this = static_cast<const StreamExt&>(other);
    }
};

// Fills a write transaction for a run of beats (one byte per beat).
inline void stream_payload(tlm::tlm_generic_payload& p, std::uint8_t* data, unsigned beats,
                           StreamExt& ext) {
    p.set_command(tlm::TLM_WRITE_COMMAND);
    p.set_address(0);
    p.set_data_ptr(data);
    p.set_data_length(beats);
    p.set_streaming_width(beats);
    p.set_byte_enable_ptr(nullptr);
    p.set_dmi_allowed(false);
    p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    p.set_extension(&ext);
}

}  // namespace binofeat::model
