#include "io/frame_work.hpp"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <ctime>

namespace binofeat {

namespace {
constexpr int kKeepBehind = 8;  // frames kept behind the latest one asked for
constexpr std::size_t kServed = 4;
}  // namespace

CheckedExtractor::CheckedExtractor(int width, int height, const ExtractorParams& params)
    : extractor_(width, height, params), width_(width), height_(height) {}

void CheckedExtractor::start_image(std::shared_ptr<const ExpectedImage> expected) {
    // Only at an image's first row (an image cut short would leave the Extractor mid-image).
    const bool fits = y_ == 0 && expected && expected->rectified &&
                      expected->rectified->width == width_ &&
                      expected->rectified->height == height_ &&
                      expected->row_end.size() == static_cast<std::size_t>(height_);
    expected_ = fits ? std::move(expected) : nullptr;
}

void CheckedExtractor::push_row(const std::uint8_t* row, std::vector<Feature>& out) {
    const int y = y_;
    y_ = y_ + 1 == height_ ? 0 : y_ + 1;
    ++rows_;
    const ExpectedImage* x = expected_.get();
    if (x != nullptr &&
        std::memcmp(row, x->rectified->row(y), static_cast<std::size_t>(width_)) == 0) {
        const std::uint32_t from = y ? x->row_end[static_cast<std::size_t>(y) - 1] : 0,
                            to = x->row_end[static_cast<std::size_t>(y)];
        out.insert(out.end(), x->features.begin() + from, x->features.begin() + to);
        ++rows_expected_;
        // The next row arrives a row time from now: its expected bytes into the cache meanwhile.
        if (y + 1 < height_) prefetch(x->rectified->row(y + 1), static_cast<std::size_t>(width_));
    } else {
        if (x != nullptr) {
            // The first row that differs: the Extractor catches up on the rows before.
            discard_.clear();
            for (int r = 0; r < y; ++r) extractor_.push_row(x->rectified->row(r), discard_);
            expected_.reset();
        }
        extractor_.push_row(row, out);
    }
    if (y_ == 0) expected_.reset();
}

namespace {
// A worker keeps its extractor from image to image: constructing one allocates and clears a
// third of a megabyte (and the fresh pages fault). An extractor is back at its start after an
// image's last row; one left mid-image by an exception is dropped. `owner` names the FrameWork
// and so its parameters (a number no other FrameWork of the process gets).
struct WorkerExtractor {
    std::uint64_t owner = 0;
    std::unique_ptr<Extractor> extractor;
};
thread_local WorkerExtractor t_extractor;

std::atomic<std::uint64_t> g_frame_works{0};
}  // namespace

std::uint64_t thread_cpu_ns() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<std::uint64_t>(t.tv_sec) * 1000000000u +
           static_cast<std::uint64_t>(t.tv_nsec);
}

struct FrameWork::Pool {
    explicit Pool(int workers)
        : limit(oneapi::tbb::global_control::max_allowed_parallelism,
                static_cast<std::size_t>(workers) + 1),
          arena(workers, 0) {}
    // oneTBB allows the cores minus one workers unless told: the simulation thread is not one.
    oneapi::tbb::global_control limit;
    oneapi::tbb::task_arena arena;  // workers only: the simulation thread does not join
};

FrameWork::FrameWork(FrameSource& inner, const RectifyMap* const maps[2],
                     const ExtractorParams& params, bool expect, int workers, int lookahead,
                     int end)
    : inner_(inner),
      maps_{maps[0], maps[1]},
      params_(params),
      expect_(expect),
      lookahead_(std::max(lookahead, 1)),
      end_(end),
      source_(*this),
      pool_(std::make_unique<Pool>(std::max(workers, 1))),
      serial_(++g_frame_works) {
    for (int c = 0; c < 2; ++c) identity_[c] = maps_[c] == nullptr || maps_[c]->is_identity();
    std::lock_guard<std::mutex> lk(m_);
    schedule_locked();
}

FrameWork::~FrameWork() {
    std::unique_lock<std::mutex> lk(m_);
    stop_ = true;
    changed_.wait(lk, [this] { return running_ == 0; });
}

void FrameWork::spawn_locked(std::function<void()> task) {
    ++running_;
    try {
        pool_->arena.enqueue([this, task = std::move(task)] {
            const std::uint64_t cpu0 = thread_cpu_ns();
            try {
                task();
            } catch (...) {  // the tasks catch their own; nothing may leave a worker
            }
            cpu_ns_ += thread_cpu_ns() - cpu0;
            std::lock_guard<std::mutex> lk(m_);
            --running_;
            changed_.notify_all();
        });
    } catch (...) {
        --running_;
        throw;
    }
}

FrameWork::Entry FrameWork::fetch(int n) {
    std::lock_guard<std::mutex> lk(inner_mutex_);
    Entry e;
    for (int c = 0; c < inner_.cameras(); ++c)
        e.image[c] = std::make_shared<const ImageU8>(inner_.frame(c, n));
    return e;
}

bool FrameWork::Source::has_frame(int n) {
    std::lock_guard<std::mutex> lk(w_.inner_mutex_);
    return w_.inner_.has_frame(n);
}

int FrameWork::Source::frame_key(int n) {
    std::lock_guard<std::mutex> lk(w_.inner_mutex_);
    return w_.inner_.frame_key(n);
}

void FrameWork::schedule_locked() {
    if (stop_ || ended_ || reading_ >= 0 || next_ > asked_ + lookahead_) return;
    if (end_ >= 0 && next_ >= end_) return;
    const int n = next_++;
    if (entries_.count(n)) return schedule_locked();  // a camera read it itself
    reading_ = n;
    try {
        spawn_locked([this, n] { read_task(n); });
    } catch (...) {
        reading_ = -1;
        ended_ = true;  // no reading ahead: the cameras read for themselves
    }
}

void FrameWork::read_task(int n) {
    Entry e;
    bool ok = true;
    int key = -1;                      // the source's name for the frame's images, if it has one
    bool seen = false, again = false;  // a visit of it was memoised; it comes again in the run
    try {
        bool held = true;
        {
            std::lock_guard<std::mutex> lk(inner_mutex_);
            held = inner_.has_frame(n);
            if (held) key = inner_.frame_key(n);
            if (key >= 0) {
                const int next = inner_.next_visit(n);
                again = next >= 0 && (end_ < 0 || next < end_);
            }
        }
        if (key >= 0) {
            std::lock_guard<std::mutex> lk(m_);
            const auto it = memo_.find(key);
            if (it != memo_.end()) {
                e = it->second;
                seen = true;
            }
        }
        if (!held) {
            ok = false;  // past the input's end: nothing to read ahead
        } else if (!seen) {
            e = fetch(n);
        }
    } catch (...) {
        ok = false;  // the camera's own read meets the error and reports it
    }
    std::lock_guard<std::mutex> lk(m_);
    reading_ = -1;
    if (!ok) {
        ended_ = true;
    } else {
        const int cameras = inner_.cameras();
        // Memoised only if it comes again: frames that never repeat (a camera's) would fill the
        // memo with fresh memory for nothing, page fault by page fault.
        if (key >= 0 && !seen && again) {
            std::size_t bytes = 0;
            for (int c = 0; c < cameras; ++c) bytes += e.image[c]->data.size();
            if (memo_bytes_ + bytes <= kMemoBytes && memo_.emplace(key, e).second)
                memo_bytes_ += bytes;
        }
        for (int c = 0; c < cameras; ++c) e.working[c] = false;
        auto [it, inserted] = entries_.emplace(n, std::move(e));
        if (inserted && expect_ && !stop_) {
            for (int c = 0; c < cameras; ++c) {
                if (it->second.expected[c]) continue;  // known from the frame's earlier visit
                try {
                    spawn_locked([this, n, key, c, img = it->second.image[c]] {
                        expect_task(n, key, c, img);
                    });
                    it->second.working[c] = true;
                } catch (...) {  // no expected image: the extractor extracts
                }
            }
        }
        evict_locked();
    }
    schedule_locked();
    changed_.notify_all();
}

void FrameWork::expect_task(int n, int key, int camera, std::shared_ptr<const ImageU8> image) {
    std::shared_ptr<ExpectedImage> x;
    WorkerExtractor& mine = t_extractor;
    try {
        x = std::make_shared<ExpectedImage>();
        x->camera = image;
        x->rectified = identity_[camera]
                           ? image
                           : std::make_shared<const ImageU8>(remap(*image, *maps_[camera]));
        if (!mine.extractor || mine.owner != serial_ || mine.extractor->width() != image->width ||
            mine.extractor->height() != image->height) {
            mine.extractor.reset();
            mine.extractor = std::make_unique<Extractor>(image->width, image->height, params_);
            mine.owner = serial_;
        }
        Extractor& extractor = *mine.extractor;
        x->row_end.reserve(static_cast<std::size_t>(image->height));
        for (int y = 0; y < image->height; ++y) {
            extractor.push_row(x->rectified->row(y), x->features);
            x->row_end.push_back(static_cast<std::uint32_t>(x->features.size()));
        }
    } catch (...) {
        x.reset();  // the extractor works it out itself
        mine.extractor.reset();
    }
    std::lock_guard<std::mutex> lk(m_);
    const auto memo = memo_.find(key);
    if (x && memo != memo_.end() && memo->second.image[camera] == image) {
        // What the memo then holds besides the image: a rectified copy and the key points.
        const std::size_t bytes = (x->rectified != image ? x->rectified->data.size() : 0) +
                                  x->features.size() * sizeof(Feature) +
                                  x->row_end.size() * sizeof(std::uint32_t);
        if (memo_bytes_ + bytes <= kMemoBytes) {
            memo->second.expected[camera] = x;
            memo_bytes_ += bytes;
        }
    }
    const auto it = entries_.find(n);
    if (it != entries_.end()) {
        it->second.expected[camera] = std::move(x);
        it->second.working[camera] = false;
    }
    changed_.notify_all();
}

void FrameWork::evict_locked() {
    for (auto it = entries_.begin(); it != entries_.end();) {
        const Entry& e = it->second;
        const bool served = std::find(served_.begin(), served_.end(), it->first) != served_.end();
        if (it->first < asked_ - kKeepBehind && !served && !e.working[0] && !e.working[1]) {
            it = entries_.erase(it);
        } else {
            ++it;
        }
    }
}

const ImageU8& FrameWork::frame(int camera, int n) {
    std::unique_lock<std::mutex> lk(m_);
    if (n > asked_) {
        asked_ = n;
        schedule_locked();
    }
    auto serve = [&](const Entry& e) -> const ImageU8& {
        if (std::find(served_.begin(), served_.end(), n) == served_.end()) {
            served_.push_back(n);
            if (served_.size() > kServed) served_.erase(served_.begin());
        }
        evict_locked();
        return *e.image[camera];
    };
    while (true) {
        const auto it = entries_.find(n);
        if (it != entries_.end() && it->second.image[camera]) return serve(it->second);
        // The read ahead will get there: wait for it.
        const bool coming =
            !stop_ && !ended_ && (reading_ == n || (n >= next_ && (end_ < 0 || n < end_)));
        if (!coming) break;
        changed_.wait(lk);
    }
    // Not read ahead (behind the window, or the reading stopped): read it here. An input
    // error goes to the caller as from the source itself.
    lk.unlock();
    Entry e = fetch(n);
    lk.lock();
    const auto it = entries_.emplace(n, std::move(e)).first;
    return serve(it->second);
}

std::shared_ptr<const ExpectedImage> FrameWork::expected(int camera, int n) {
    std::unique_lock<std::mutex> lk(m_);
    changed_.wait(lk, [&] {
        const auto it = entries_.find(n);
        return it == entries_.end() || !it->second.working[camera];
    });
    const auto it = entries_.find(n);
    return it == entries_.end() ? nullptr : it->second.expected[camera];
}

}  // namespace binofeat
