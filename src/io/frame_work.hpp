// The functional work of the frames, done ahead of the simulation on worker threads (oneTBB):
// reading or rendering each camera frame, and what the feature extractor will find in it once
// rectified. The SystemC model still moves every pixel through its blocks at the cycles its
// timing computes; the extractor takes a precomputed row's key points only when the row that
// reached it is byte for byte the one this work expected (models/feature_extractor.cpp), so the
// outputs are those of a single-threaded run whatever the threads do. docs/benchmarks.md,
// "Threads".
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "algorithm/extractor.hpp"
#include "algorithm/rectify.hpp"
#include "io/frame_source.hpp"

namespace binofeat {

// One camera frame as the extractor should see it: rectified, with the key points each row
// completes (the Extractor's output for row y is features[row_end[y - 1], row_end[y]) ).
struct ExpectedImage {
    // The camera's image it was worked out from.
    std::shared_ptr<const ImageU8> camera;
    // The camera's own image where its rectification is the identity (no copy).
    std::shared_ptr<const ImageU8> rectified;
    std::vector<Feature> features;
    std::vector<std::uint32_t> row_end;
};

// What the worker threads expect camera c's camera frame n to give (nullptr: not known).
using ExpectedImages =
    std::function<std::shared_ptr<const ExpectedImage>(int camera, int camera_frame)>;

// An Extractor that takes its key points from an ExpectedImage while the rows pushed are the
// expected image's, byte for byte, and extracts them itself from the first row that differs
// (after feeding its Extractor the rows before, which were the expected ones). Its output is
// always the Extractor's on the rows pushed.
class CheckedExtractor {
  public:
    CheckedExtractor(int width, int height, const ExtractorParams& params);
    // At the start of an image: what it should be (nullptr: extract every row).
    void start_image(std::shared_ptr<const ExpectedImage> expected);
    // As Extractor::push_row.
    void push_row(const std::uint8_t* row, std::vector<Feature>& out);
    // Rows whose key points came from the expected image, and all rows pushed.
    std::uint64_t rows_expected() const { return rows_expected_; }
    std::uint64_t rows() const { return rows_; }

  private:
    Extractor extractor_;
    int width_, height_;
    int y_ = 0;  // the row of the image being pushed
    std::shared_ptr<const ExpectedImage> expected_;
    std::vector<Feature> discard_;
    std::uint64_t rows_expected_ = 0, rows_ = 0;
};

// CPU nanoseconds the calling thread has used.
std::uint64_t thread_cpu_ns();

class FrameWork {
  public:
    // `maps[c]` is camera c's rectification (identity or not). `workers` threads work ahead of
    // the simulation, at most `lookahead` camera frames past the latest one asked for and, with
    // `end` >= 0, not at frame `end` or later (a frame asked for there is read when asked); with
    // `expect` false they only read the frames.
    FrameWork(FrameSource& inner, const RectifyMap* const maps[2], const ExtractorParams& params,
              bool expect, int workers, int lookahead = 4, int end = -1);
    static constexpr std::size_t kMemoBytes = std::size_t{128} << 20;
    ~FrameWork();
    FrameWork(const FrameWork&) = delete;
    FrameWork& operator=(const FrameWork&) = delete;

    // The cameras' source: the inner source's frames, read ahead.
    FrameSource& source() { return source_; }
    // What the extractor should find in camera c's frame n, waiting for it if it is being
    // worked on; nullptr if it is not (the caller extracts itself).
    std::shared_ptr<const ExpectedImage> expected(int camera, int n);
    // The CPU seconds the workers' tasks have used so far.
    double cpu_seconds() const { return 1e-9 * static_cast<double>(cpu_ns_.load()); }

  private:
    class Source final : public FrameSource {
      public:
        explicit Source(FrameWork& w) : w_(w) {}
        int width() const override { return w_.inner_.width(); }
        int height() const override { return w_.inner_.height(); }
        int cameras() const override { return w_.inner_.cameras(); }
        const ImageU8& frame(int camera, int n) override { return w_.frame(camera, n); }
        bool has_frame(int n) override;
        int frame_key(int n) override;
        std::string describe() const override { return w_.inner_.describe(); }

      private:
        FrameWork& w_;
    };
    struct Entry {
        std::shared_ptr<const ImageU8> image[2];
        std::shared_ptr<const ExpectedImage> expected[2];
        bool working[2] = {false, false};  // expected[c] is being computed
    };
    friend class Source;

    const ImageU8& frame(int camera, int n);
    // Reads frame n from the inner source (under its lock).
    Entry fetch(int n);
    // Starts reading the next frame if the lookahead allows and no read is running.
    void schedule_locked();
    void read_task(int n);
    void expect_task(int n, int key, int camera, std::shared_ptr<const ImageU8> image);
    void evict_locked();
    void spawn_locked(std::function<void()> task);

    FrameSource& inner_;
    const RectifyMap* maps_[2];
    bool identity_[2];
    ExtractorParams params_;
    bool expect_;
    int lookahead_;
    int end_;
    Source source_;

    std::mutex inner_mutex_;  // the inner source is not thread-safe
    std::mutex m_;            // the rest
    std::condition_variable changed_;
    std::map<int, Entry> entries_;
    // The frames the source says repeat within the run (FrameSource::frame_key, next_visit), by
    // key, with what is expected of them: a frame seen before is neither read nor extracted
    // again. Up to kMemoBytes in
    // all (images, rectified copies, key points).
    std::map<int, Entry> memo_;
    std::size_t memo_bytes_ = 0;
    std::vector<int> served_;  // the last frames frame() returned: kept (FrameSource's promise)
    int asked_ = -1;           // the latest frame a camera asked for
    int next_ = 0;             // the next frame to read ahead
    int reading_ = -1;         // the frame being read ahead, if any
    bool stop_ = false, ended_ = false;
    int running_ = 0;  // tasks in flight
    std::atomic<std::uint64_t> cpu_ns_{0};

    struct Pool;
    std::unique_ptr<Pool> pool_;
    const std::uint64_t serial_;  // this FrameWork's number: the workers' extractors know it
};

}  // namespace binofeat
