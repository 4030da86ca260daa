#include "capture/capture.hpp"

#include <cstring>

#include "common/axi.hpp"
#include "common/stream.hpp"

namespace binofeat::model {

Capture::Capture(sc_core::sc_module_name name, int camera, const CaptureConfig& cfg, int width,
                 bool triggered, int register_access_cycles, const AxiPort& port, const Clock& pl,
                 const AddressMap& map, FrameBuffers& buffers, Stats& stats, Tracer& tracer)
    : sc_module(name),
      cam2cap("cam2cap", this, &Capture::stream),
      cap2ddr("cap2ddr"),
      regs("regs"),
      camera_(camera),
      name_(basename()),
      cfg_(cfg),
      width_(width),
      port_(port),
      pl_(pl),
      map_(map),
      buffers_(buffers),
      stats_(stats),
      regfile_({{0x0, "CTRL", Access::RW, 0, "bit 0: enable capture and the camera"},
                {0x4, "FRAMES", Access::RO, 0, "frames written to DDR"},
                {0x8, "LOST_LINES", Access::RO, 0, "lines lost to a full line FIFO"}}),
      line_(static_cast<std::size_t>(width)),
      activity_(stats.activity(basename(), tracer.probe(basename(), "busy", 1))) {
    regs.register_b_transport(&regfile_, &RegisterFile::b_transport);
    fifo_fill_ = Stats::Level(stats, name_ + ".fifo");
    regfile_.set_access_time(pl_.at(static_cast<std::uint64_t>(register_access_cycles)));
    regfile_.on_write([this](const std::string& reg, std::uint32_t v) {
        if (reg == "CTRL" && (v & 1) && !enabled_) {
            enabled_ = true;
            if (on_enable) on_enable();
        }
    });
    fifo_level_ = tracer.probe(basename(), "fifo_lines", 8);
    bank_probe_ = tracer.probe(basename(), "bank", 2);
    SC_HAS_PROCESS(Capture);
    SC_THREAD(cdc);
    SC_THREAD(writer);
    if (camera == 0 && triggered) SC_THREAD(trigger);
}

void Capture::trigger() {
    while (true) {
        buffers_.reserve();
        if (on_trigger) on_trigger();
    }
}

void Capture::level(const sc_core::sc_time& t) {
    fifo_level_.set(static_cast<std::uint64_t>(lines_), t);
    fifo_fill_.set(static_cast<std::uint64_t>(cfg_.fifo_lines), static_cast<std::uint64_t>(lines_),
                   t);
}

void Capture::stream(int, StreamTransfer& t, sc_core::sc_time& delay) {
    if (t.kind == StreamTransfer::Kind::Vsync) {
        t.status = StreamTransfer::Status::Ok;
        frame_ = t.frame;
        bank_ = buffers_.acquire(camera_, frame_, sc_core::sc_time_stamp() + delay);
        t.wanted = bank_ >= 0;
        if (bank_ >= 0) bank_probe_.set(static_cast<std::uint64_t>(bank_));
        return;
    }
    if (t.frame != frame_ || t.first_beat < 0 ||
        t.first_beat + static_cast<long>(t.beats) > width_) {
        t.status = StreamTransfer::Status::Error;  // not of the current frame, or off the line
        return;
    }
    t.status = StreamTransfer::Status::Ok;
    // The beats arrive back to back; act when the last of them has been sampled.
    sc_core::wait(delay + t.beat_period * t.beats);
    delay = sc_core::SC_ZERO_TIME;
    if (bank_ < 0) return;
    std::memcpy(line_.data() + t.first_beat, t.data, t.beats);
    if (!t.eol) return;
    const std::uint64_t ready = pl_.edge_at_or_after(sc_core::sc_time_stamp()) +
                                static_cast<std::uint64_t>(cfg_.cdc_cycles);
    std::vector<std::uint8_t> bytes;
    if (!spare_lines_.empty()) {
        bytes = std::move(spare_lines_.back());
        spare_lines_.pop_back();
    }
    bytes.assign(line_.begin(), line_.end());
    crossing_.push_back({frame_, bank_, t.line, ready, true, std::move(bytes)});
    if (t.eof) crossing_.push_back({frame_, bank_, -1, ready, true, {}});  // end of frame
    crossed_.notify(sc_core::SC_ZERO_TIME);
}

// The clock-domain crossing: a line enters the line FIFO when it reaches the PL side, if there
// is room; otherwise it is lost and its frame aborted (the rest of its lines are dropped and
// its end-of-frame marker says so).
void Capture::cdc() {
    while (true) {
        while (crossing_.empty()) sc_core::wait(crossed_);
        pl_.wait_until(crossing_.front().ready_cycle);
        LineJob job = std::move(crossing_.front());
        crossing_.pop_front();
        if (job.y < 0) {
            job.ok = aborted_frame_ != job.frame;
        } else if (aborted_frame_ == job.frame) {
            lost_line();  // the rest of an aborted frame is not written either
            continue;
        } else if (lines_ >= cfg_.fifo_lines) {
            aborted_frame_ = job.frame;
            stats_.count(name_ + ".frames_aborted");
            lost_line();
            continue;
        } else {
            ++lines_;
            level(sc_core::sc_time_stamp());
        }
        fifo_.push_back(std::move(job));
        pushed_.notify(sc_core::SC_ZERO_TIME);
    }
}

void Capture::lost_line() {
    stats_.count(name_ + ".lost_lines");
    regfile_.set("LOST_LINES", regfile_.read("LOST_LINES") + 1);
}

void Capture::writer() {
    const AxiMaster master = port_.master(static_cast<unsigned>(camera_), &in_flight_);
    sc_core::sc_time first_write;
    while (true) {
        while (fifo_.empty()) sc_core::wait(pushed_);
        pl_.wait_until(fifo_.front().ready_cycle);
        LineJob job = std::move(fifo_.front());
        if (job.y < 0) {
            // The frame is in DDR when its last write response has returned.
            if (last_response_ > sc_core::sc_time_stamp()) {
                sc_core::wait(last_response_ - sc_core::sc_time_stamp());
            }
            fifo_.pop_front();
            if (job.ok) regfile_.set("FRAMES", regfile_.read("FRAMES") + 1);
            buffers_.complete(camera_, job.frame, job.bank, job.ok, first_write,
                              sc_core::sc_time_stamp());
            continue;
        }
        if (job.frame == aborted_frame_) {  // a lost frame's queued lines are flushed unwritten
            fifo_.pop_front();
            lost_line();
            --lines_;
            level(sc_core::sc_time_stamp());
            continue;
        }
        const sc_core::sc_time begin = sc_core::sc_time_stamp();
        if (job.y == 0) first_write = begin;
        const std::uint64_t base =
            map_.bank(camera_, job.bank) + static_cast<std::uint64_t>(job.y) * width_;
        // The line's bursts are outstanding together; its FIFO slot is free once the controller
        // has taken the last beat, while the write responses may still be on their way.
        const Phases ph = burst_run(cap2ddr, master, tlm::TLM_WRITE_COMMAND, base, job.bytes.data(),
                                    job.bytes.size());
        last_response_ = std::max(last_response_, sc_core::sc_time_stamp() + ph.response);
        sc_core::wait(ph.data_end);
        fifo_.pop_front();
        --lines_;
        level(sc_core::sc_time_stamp());
        activity_.add(begin, sc_core::sc_time_stamp());
        spare_lines_.push_back(std::move(job.bytes));
    }
}

}  // namespace binofeat::model
