// Pixel streams over TLM-2.0 with a protocol of their own. The DVP link (camera -> capture) and
// the AXI4-Stream link (rectifier -> feature extractor) carry a StreamTransfer, not a generic
// payload: the side-band signals are fields, so no base-protocol target can ever be handed a
// transaction whose meaning lives in an extension it is allowed to ignore, and no boundary is
// a zero-length write.
//
// One transfer is a run of beats of one line (a whole line in the default mode, one beat in the
// cycle-stepped check mode), valid back to back from the call, one per `beat_period`. A DVP
// VSYNC pulse is a transfer of kind Vsync with no beats: the sensor's VSYNC line, on which the
// capture answers whether it has a buffer for the frame. AXI4-Stream has no such pulse: start
// of frame is TUSER on the first beat (`sof`), end of line TLAST (`eol`).
#pragma once

#include <cstdint>
#include <systemc>
#include <tlm>

namespace binofeat::model {

struct StreamTransfer {
    enum class Kind { Vsync, Pixels };
    enum class Status { Incomplete, Ok, Error };
    Kind kind = Kind::Pixels;
    const std::uint8_t* data = nullptr;  // `beats` bytes, one 8-bit pixel per beat
    unsigned beats = 0;
    int frame = 0;                 // processed-frame (or camera-frame) index
    int camera = 0;                // 0 left, 1 right
    int line = 0;                  // row of the first beat
    int first_beat = 0;            // column of the first beat
    bool sof = false;              // TUSER: the first beat is the first pixel of a frame
    bool eol = false;              // TLAST: the last beat is the last pixel of its line
    bool eof = false;              // the last beat is the last pixel of the frame
    sc_core::sc_time beat_period;  // beats are valid back to back, one per period, from the call
    bool wanted = true;            // reply to a Vsync: false if the receiver drops the frame
    Status status = Status::Incomplete;

    bool ok() const { return status == Status::Ok; }
};

// The protocol-types class: the sockets of a stream link bind only to each other, never to a
// memory-mapped (base-protocol) socket.
struct StreamProtocol {
    using tlm_payload_type = StreamTransfer;
    using tlm_phase_type = tlm::tlm_phase;
};

// The two ends of a stream link: blocking transport only (a transfer returns when the receiver
// has taken its beats, which is how back-pressure reaches the sender).
class StreamInitiatorSocket : public tlm::tlm_initiator_socket<8, StreamProtocol>,
                              private tlm::tlm_bw_transport_if<StreamProtocol> {
  public:
    explicit StreamInitiatorSocket(const char* name)
        : tlm::tlm_initiator_socket<8, StreamProtocol>(name) {
        bind(static_cast<tlm::tlm_bw_transport_if<StreamProtocol>&>(*this));
    }

  private:
    tlm::tlm_sync_enum nb_transport_bw(StreamTransfer&, tlm::tlm_phase&,
                                       sc_core::sc_time&) override {
        SC_REPORT_ERROR(name(), "stream links are blocking only");
        return tlm::TLM_COMPLETED;
    }
    void invalidate_direct_mem_ptr(sc_dt::uint64, sc_dt::uint64) override {}
};

template <typename Module>
class StreamTargetSocket : public tlm::tlm_target_socket<8, StreamProtocol>,
                           private tlm::tlm_fw_transport_if<StreamProtocol> {
  public:
    using Callback = void (Module::*)(int, StreamTransfer&, sc_core::sc_time&);
    // `tag` is passed to the callback (the lane of a block with several inputs).
    StreamTargetSocket(const char* name, Module* module, Callback callback, int tag = 0)
        : tlm::tlm_target_socket<8, StreamProtocol>(name),
          module_(module),
          callback_(callback),
          tag_(tag) {
        bind(static_cast<tlm::tlm_fw_transport_if<StreamProtocol>&>(*this));
    }

  private:
    void b_transport(StreamTransfer& t, sc_core::sc_time& delay) override {
        (module_->*callback_)(tag_, t, delay);
    }
    tlm::tlm_sync_enum nb_transport_fw(StreamTransfer& t, tlm::tlm_phase&,
                                       sc_core::sc_time&) override {
        t.status = StreamTransfer::Status::Error;
        SC_REPORT_ERROR(name(), "stream links are blocking only");
        return tlm::TLM_COMPLETED;
    }
    bool get_direct_mem_ptr(StreamTransfer&, tlm::tlm_dmi&) override { return false; }
    unsigned int transport_dbg(StreamTransfer&) override { return 0; }

    Module* module_;
    Callback callback_;
    int tag_;
};

}  // namespace binofeat::model
