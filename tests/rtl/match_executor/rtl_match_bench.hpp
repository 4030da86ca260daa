// A cycle-by-cycle bench around the verilated multi buffer + match executor (match_test_top.sv):
// a writer that fills the multi buffer's sections as the extractor does (acquire, one record per
// cycle, close), the registers, and a Tx FIFO of a given depth drained at a given pattern. It
// records, per frame, the cycle the executor took it, the result words, the cycle of its
// end-of-frame word, the runs of FSM states and the cycles a word waited for tx_ready.
#pragma once

#include <verilated.h>

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "algorithm/feature.hpp"
#include "match_executor/match_executor_verilated.hpp"

namespace binofeat::rtl_test {

enum class Fsm { Idle = 0, Load = 1, Running = 2, Transport = 3, Clear = 4 };

struct Run {
    Fsm state;
    std::uint64_t cycles;
    std::uint64_t stalls;  // cycles of the run a word waited for tx_ready
    bool operator==(const Run& o) const {
        return state == o.state && cycles == o.cycles && stalls == o.stalls;
    }
};

struct FrameRecord {
    std::uint64_t start = 0, end = 0;  // frame_take's cycle, the end-of-frame word's cycle
    bool done = false;
    std::vector<std::uint64_t> words;
    std::vector<Run> runs;     // from start to end, IDLE cycles left out
    std::uint64_t stalls = 0;  // cycles in [start, end) with tx_valid and not tx_ready
};

struct Image {
    int frame;
    int camera;                    // 0 left, 1 right
    std::vector<Feature> records;  // offered to the section (those past its capacity are dropped)
};

struct BenchSettings {
    bool binocular = true;
    MatchParams params;
    std::size_t tx_depth = 64;  // the Tx FIFO
    int drain_period = 1;       // the FIFO's reader takes a word every drain_period cycles
    int write_gap = 0;          // idle cycles between the writer's records
    std::uint64_t max_cycles = 20'000'000;
};

// The 148-bit record as 32-bit words: rtl_record_words (the co-simulation's transactor uses it
// too).
using model::rtl_record_words;

template <typename Top>
class Bench {
  public:
    explicit Bench(const BenchSettings& s) : s_(s), context_(std::make_unique<VerilatedContext>()) {
        top_ = std::make_unique<Top>(context_.get(), "top");
        top_->binocular = s_.binocular;
        top_->hamming_threshold = static_cast<std::uint32_t>(s_.params.hamming_threshold);
        top_->parallel_tolerance = static_cast<std::uint32_t>(s_.params.parallel_tolerance);
        top_->max_disparity = static_cast<std::uint32_t>(s_.params.max_disparity);
        top_->ratio_percent = static_cast<std::uint32_t>(s_.params.ratio_percent);
        top_->left_right = s_.params.left_right ? 1u : 0u;
        top_->reset = 1;
        for (int i = 0; i < 3; ++i) edge();
        top_->reset = 0;
        cycle_ = 0;
    }
    ~Bench() { top_->final(); }

    // Writes every image in order and runs until `frames` frames have sent their end-of-frame
    // word (false if max_cycles came first).
    bool run(std::vector<Image> images, std::size_t frames) {
        images_ = std::move(images);
        while (finished() < frames) {
            if (cycle_ >= s_.max_cycles) return false;
            step();
        }
        return true;
    }
    const std::vector<FrameRecord>& frames() const { return frames_; }

  private:
    std::size_t finished() const {
        std::size_t n = 0;
        for (const FrameRecord& f : frames_) n += f.done ? 1 : 0;
        return n;
    }
    void edge() {
        top_->clock = 0;
        top_->eval();
        top_->clock = 1;
        top_->eval();
    }

    // The writer's inputs for this cycle (valid does not wait for ready).
    void drive_writer() {
        top_->acquire_valid = 0;
        top_->write_valid = 0;
        top_->close_valid = 0;
        if (image_ >= images_.size()) return;
        const Image& im = images_[image_];
        if (phase_ == Phase::Acquire) {
            top_->acquire_valid = 1;
            top_->acquire_camera = static_cast<std::uint8_t>(im.camera);
            top_->acquire_frame = static_cast<std::uint8_t>(im.frame & 15);
        } else if (phase_ == Phase::Write && gap_ == 0) {
            top_->write_valid = 1;
            top_->write_section = section_;
            const auto w = rtl_record_words(im.records[record_]);
            for (int i = 0; i < 5; ++i) top_->write_record[i] = w[static_cast<std::size_t>(i)];
        } else if (phase_ == Phase::Close) {
            top_->close_valid = 1;
            top_->close_section = section_;
        }
    }
    // After the settle: which of the writer's transfers happen at this edge.
    void advance_writer() {
        if (image_ >= images_.size()) return;
        const Image& im = images_[image_];
        if (phase_ == Phase::Acquire && top_->acquire_ready) {
            section_ = top_->acquire_section;
            record_ = 0;
            gap_ = 0;
            phase_ = im.records.empty() ? Phase::Close : Phase::Write;
        } else if (phase_ == Phase::Write) {
            if (gap_ > 0) {
                --gap_;
            } else {
                gap_ = s_.write_gap;
                if (++record_ == im.records.size()) phase_ = Phase::Close;
            }
        } else if (phase_ == Phase::Close) {
            ++image_;
            phase_ = Phase::Acquire;
        }
    }

    void step() {
        drive_writer();
        const bool ready = fifo_.size() < s_.tx_depth;
        top_->tx_ready = ready;
        top_->clock = 0;
        top_->eval();

        // The Tx port: a word moves when valid and ready; an end-of-frame word closes the oldest
        // open frame (that of a frame taken in this cycle only if no other is open).
        const bool valid = top_->tx_valid;
        bool taken = false;
        if (top_->frame_take && open_ == frames_.size()) {
            frames_.push_back({});
            frames_.back().start = cycle_;
            taken = true;
        }
        if (valid && ready) {
            FrameRecord& f = frames_[open_];
            if (top_->tx_end_of_frame) {
                f.end = cycle_;
                f.done = true;
                ++open_;
            } else {
                f.words.push_back(top_->tx_data);
            }
            fifo_.push_back(top_->tx_data);
        }
        if (top_->frame_take && !taken) {
            frames_.push_back({});
            frames_.back().start = cycle_;
        }
        if (open_ < frames_.size() && frames_[open_].start <= cycle_) {
            FrameRecord& f = frames_[open_];
            const bool stalled = valid && !ready;
            f.stalls += stalled ? 1 : 0;
            const auto state = static_cast<Fsm>(top_->fsm_state);
            if (state != Fsm::Idle) {
                if (f.runs.empty() || f.runs.back().state != state) f.runs.push_back({state, 0, 0});
                ++f.runs.back().cycles;
                f.runs.back().stalls += stalled ? 1 : 0;
            }
        }
        advance_writer();

        top_->clock = 1;
        top_->eval();
        if (!fifo_.empty() && (cycle_ % static_cast<std::uint64_t>(s_.drain_period)) == 0)
            fifo_.pop_front();
        ++cycle_;
    }

    enum class Phase { Acquire, Write, Close };
    BenchSettings s_;
    std::unique_ptr<VerilatedContext> context_;
    std::unique_ptr<Top> top_;
    std::uint64_t cycle_ = 0;
    std::vector<Image> images_;
    std::size_t image_ = 0, record_ = 0;
    Phase phase_ = Phase::Acquire;
    int gap_ = 0;
    std::uint8_t section_ = 0;
    std::deque<std::uint64_t> fifo_;
    std::vector<FrameRecord> frames_;
    std::size_t open_ = 0;  // the oldest frame without its end-of-frame word
};

}  // namespace binofeat::rtl_test
