// The frame buffers' bank policies (docs/timing.md, "Frame buffers" and "Ping-pong buffers"):
// each case drives one FrameBuffers directly, in place of the two captures (acquire at VSYNC,
// complete when the last write response is back) and the rectifier (wait_pair, then release
// once it has read the frame), at given PL cycles, and compares which bank every camera frame
// got, when and which frame the rectifier was handed, and the drop counters with what the rule
// gives by hand. All cases run in one elaboration; the checks run after sc_start as GoogleTest
// cases over what the run recorded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "frame_buffers/frame_buffers.hpp"
#include "frame_buffers/frame_buffers_config.hpp"
#include "models/bench.hpp"

namespace binofeat::model {
namespace {

constexpr std::uint64_t kCyclePs = 10000;  // the PL clock, 100 MHz

std::uint64_t now_cycle() {
    return sc_core::sc_time_stamp().value() / kCyclePs;
}
void wait_until_cycle(std::uint64_t cycle) {
    const sc_core::sc_time t = sc_core::sc_time::from_value(cycle * kCyclePs);
    if (t > sc_core::sc_time_stamp()) sc_core::wait(t - sc_core::sc_time_stamp());
}
// Half a cycle after `cycle`: every action of the benches is on an edge, so the state seen
// there is the one the edge's actions left.
void wait_until_after(std::uint64_t cycle) {
    const sc_core::sc_time t = sc_core::sc_time::from_value(cycle * kCyclePs + kCyclePs / 2);
    if (t > sc_core::sc_time_stamp()) sc_core::wait(t - sc_core::sc_time_stamp());
}

// What the rectifier was handed: when, which camera frame, in which banks.
struct Taken {
    std::uint64_t cycle;
    int camera_frame, left_bank, right_bank;
    bool operator==(const Taken& o) const {
        return cycle == o.cycle && camera_frame == o.camera_frame && left_bank == o.left_bank &&
               right_bank == o.right_bank;
    }
};
std::ostream& operator<<(std::ostream& os, const Taken& t) {
    return os << "{" << t.cycle << ", frame " << t.camera_frame << ", banks " << t.left_bank << "/"
              << t.right_bank << "}";
}

struct Record {
    std::vector<int> left_bank, right_bank;  // per camera frame (-1: dropped)
    std::vector<Taken> taken;
    std::vector<std::uint64_t> triggers;  // cycles at which reserve() returned
    std::vector<std::string> states;      // sampled bank states
    std::map<std::string, std::uint64_t> counters;
    int admitted = 0, discarded = 0;
};
std::map<std::string, Record> g_record;  // by case

using test::letter;

// "L:<bank 0><bank 1>.. R:..", each bank '-' free, 'W' writing, 'F' ready (full), 'R' reading.
std::string states(const FrameBuffers& buffers, int banks) {
    std::string s = "L:";
    for (int b = 0; b < banks; ++b) s += letter(buffers.state(0, b));
    s += " R:";
    for (int b = 0; b < banks; ++b) s += letter(buffers.state(1, b));
    return s;
}

// A free-running pair of cameras into one FrameBuffers: camera frame n's VSYNC at
// `period` x n (both cameras), its capture complete `capture` cycles later, and a rectifier that
// reads each pair it is handed for `read` cycles before releasing its banks.
struct FreeRunning : sc_core::sc_module {
    FrameBuffersConfig cfg;
    Stats stats;
    Tracer tracer;
    std::unique_ptr<FrameBuffers> buffers;
    Record& record;
    int frames;
    std::uint64_t period, capture, read;

    FreeRunning(sc_core::sc_module_name n, const std::string& policy, int banks, int frame_count,
                std::uint64_t frame_period, std::uint64_t capture_cycles, std::uint64_t read_cycles)
        : sc_module(n),
          record(g_record[std::string(basename())]),
          frames(frame_count),
          period(frame_period),
          capture(capture_cycles),
          read(read_cycles) {
        cfg.policy = policy;
        cfg.banks = banks;
        buffers = std::make_unique<FrameBuffers>(
            (std::string(basename()) + "_frame_buffers").c_str(), cfg, 2, stats, tracer);
        SC_HAS_PROCESS(FreeRunning);
        SC_THREAD(cameras);
        SC_THREAD(rectifier);
    }
    void cameras() {
        for (int n = 0; n < frames; ++n) {
            wait_until_cycle(period * static_cast<std::uint64_t>(n));
            const sc_core::sc_time vsync = sc_core::sc_time_stamp();
            const int left = buffers->acquire(0, n, vsync), right = buffers->acquire(1, n, vsync);
            record.left_bank.push_back(left);
            record.right_bank.push_back(right);
            if (left < 0) continue;
            wait_until_cycle(period * static_cast<std::uint64_t>(n) + capture);
            buffers->complete(0, n, left, true, vsync, sc_core::sc_time_stamp());
            buffers->complete(1, n, right, true, vsync, sc_core::sc_time_stamp());
        }
        record.counters = stats.counters();
    }
    void rectifier() {
        while (true) {
            const FrameBuffers::Pair p = buffers->wait_pair();
            record.taken.push_back({now_cycle(), p.camera_frame, p.bank[0], p.bank[1]});
            sc_core::wait(sc_core::sc_time::from_value(read * kCyclePs));
            buffers->release(0, p.bank[0]);
            buffers->release(1, p.bank[1]);
            record.counters = stats.counters();
            record.admitted = buffers->admitted();
            record.discarded = buffers->discarded();
        }
    }
};

// A bench of its own for the cases that need a particular order of calls: `script` runs as
// one thread, `sampled` cycles get the bank states recorded half a cycle after them.
struct Scripted : sc_core::sc_module {
    FrameBuffersConfig cfg;
    Stats stats;
    Tracer tracer;
    std::unique_ptr<FrameBuffers> buffers;
    Record& record;
    std::function<void(Scripted&)> script;
    std::vector<std::uint64_t> sampled;

    Scripted(sc_core::sc_module_name n, const std::string& policy, int banks,
             std::function<void(Scripted&)> run, std::vector<std::uint64_t> samples)
        : sc_module(n),
          record(g_record[std::string(basename())]),
          script(std::move(run)),
          sampled(std::move(samples)) {
        cfg.policy = policy;
        cfg.banks = banks;
        buffers = std::make_unique<FrameBuffers>(
            (std::string(basename()) + "_frame_buffers").c_str(), cfg, 2, stats, tracer);
        SC_HAS_PROCESS(Scripted);
        SC_THREAD(run_script);
        SC_THREAD(sample);
    }
    void run_script() { script(*this); }
    void sample() {
        for (const std::uint64_t c : sampled) {
            wait_until_after(c);
            record.states.push_back(states(*buffers, cfg.banks));
            record.counters = stats.counters();
            record.admitted = buffers->admitted();
            record.discarded = buffers->discarded();
        }
    }
    // Camera frame n's VSYNC now, in both cameras.
    void vsync(int n) {
        const int left = buffers->acquire(0, n, sc_core::sc_time_stamp());
        const int right = buffers->acquire(1, n, sc_core::sc_time_stamp());
        record.left_bank.push_back(left);
        record.right_bank.push_back(right);
    }
    void complete(int camera, int n, bool ok) {
        const int bank = camera == 0 ? record.left_bank[static_cast<std::size_t>(n)]
                                     : record.right_bank[static_cast<std::size_t>(n)];
        buffers->complete(camera, n, bank, ok, sc_core::sc_time_stamp(), sc_core::sc_time_stamp());
    }
};

using Banks = std::vector<int>;
using Takes = std::vector<Taken>;

// Every free-running case: a VSYNC every 100 cycles, the capture done 80 cycles after it, the
// rectifier busy 250 cycles with each pair: the cameras are 2.5 times faster than the
// processing, so the policy decides which frames are processed.

TEST(FrameBuffersPolicy, DropNewestWithTwoBanks) {
    const Record& r = g_record["drop_newest_2"];
    // f0 (VSYNC 0) bank 0, ready at 80, read 80..330. f1 (100) bank 1, ready 180. f2 (200) and
    // f3 (300): bank 0 reading, bank 1 ready: dropped. 330: bank 0 free, f1 taken until 580.
    // f4 (400) bank 0, ready 480. f5 (500): 0 ready, 1 reading: dropped. 580: f4 taken until
    // 830. f6 (600) bank 1, ready 680. f7 (700), f8 (800): dropped. 830: f6 taken until 1080.
    // f9 (900) bank 0, ready 980; taken at 1080.
    EXPECT_EQ((Banks{0, 1, -1, -1, 0, -1, 1, -1, -1, 0}), r.left_bank);
    EXPECT_EQ(r.left_bank, r.right_bank);  // a frame gets a bank in every camera or in none
    EXPECT_EQ(
        (Takes{{80, 0, 0, 0}, {330, 1, 1, 1}, {580, 4, 0, 0}, {830, 6, 1, 1}, {1080, 9, 0, 0}}),
        r.taken);
    EXPECT_EQ(10u, r.counters.at("camera_frames"));
    EXPECT_EQ(5u, r.counters.at("frames_dropped_no_bank"));
    EXPECT_EQ(0u, r.counters.count("frames_overwritten"));
    EXPECT_EQ(5, r.admitted);
    EXPECT_EQ(0, r.discarded);
}

TEST(FrameBuffersPolicy, OverwriteOldestWithTwoBanks) {
    const Record& r = g_record["overwrite_oldest_2"];
    // f0 bank 0, read 80..330. f1 bank 1 (ready 180). f2 (200): none free; the oldest frame
    // completely captured and not being read is f1: f2 takes bank 1 (ready 280). f3 (300)
    // overwrites f2 in bank 1 (ready 380). 330: bank 0 free; the oldest waiting frame, f3, is
    // still being written: taken at 380, read until 630. f4 (400) bank 0 (ready 480); f5 (500)
    // overwrites f4 (ready 580); f6 (600) overwrites f5 (ready 680): taken at 680, read until
    // 930. f7 (700) bank 1 (free since 630), ready 780; f8 (800) overwrites f7; f9 (900)
    // overwrites f8 (ready 980): taken at 980.
    EXPECT_EQ((Banks{0, 1, 1, 1, 0, 0, 0, 1, 1, 1}), r.left_bank);
    EXPECT_EQ(r.left_bank, r.right_bank);
    EXPECT_EQ((Takes{{80, 0, 0, 0}, {380, 3, 1, 1}, {680, 6, 0, 0}, {980, 9, 1, 1}}), r.taken);
    EXPECT_EQ(6u, r.counters.at("frames_overwritten"));  // f1, f2, f4, f5, f7, f8
    EXPECT_EQ(0u, r.counters.count("frames_dropped_no_bank"));
    EXPECT_EQ(10, r.admitted);
    EXPECT_EQ(6, r.discarded);
}

TEST(FrameBuffersPolicy, DropNewestWithThreeBanks) {
    const Record& r = g_record["drop_newest_3"];
    // f0, f1, f2 take banks 0, 1, 2 (ready 80, 180, 280); f0 read 80..330. f3 (300): dropped.
    // 330: f1 taken until 580; f4 (400) bank 0. f5 (500): dropped. 580: f2 taken until 830;
    // f6 (600) bank 1. f7 (700), f8 (800): dropped. 830: f4 taken until 1080; f9 (900) bank 2.
    // 1080: f6; 1330: f9.
    EXPECT_EQ((Banks{0, 1, 2, -1, 0, -1, 1, -1, -1, 2}), r.left_bank);
    EXPECT_EQ(r.left_bank, r.right_bank);
    EXPECT_EQ((Takes{{80, 0, 0, 0},
                     {330, 1, 1, 1},
                     {580, 2, 2, 2},
                     {830, 4, 0, 0},
                     {1080, 6, 1, 1},
                     {1330, 9, 2, 2}}),
              r.taken);
    EXPECT_EQ(4u, r.counters.at("frames_dropped_no_bank"));
    EXPECT_EQ(6, r.admitted);
}

TEST(FrameBuffersPolicy, OverwriteOldestWithThreeBanks) {
    const Record& r = g_record["overwrite_oldest_3"];
    // f0, f1, f2 banks 0, 1, 2; f0 read 80..330. f3 (300): the oldest waiting frames are f1
    // (ready 180) and f2 (280): f3 takes f1's bank 1 (ready 380). 330: f2 taken until 580.
    // f4 (400) bank 0 (ready 480). f5 (500): waiting f3 (bank 1), f4: f5 overwrites f3 in bank
    // 1 (ready 580). 580: f4 taken until 830; bank 2 free. f6 (600) bank 2 (ready 680). f7
    // (700): waiting f5, f6: overwrites f5 in bank 1 (ready 780). f8 (800): waiting f6, f7:
    // overwrites f6 in bank 2 (ready 880). 830: f7 taken until 1080; f9 (900) bank 0 (ready
    // 980). 1080: f8; 1330: f9.
    EXPECT_EQ((Banks{0, 1, 2, 1, 0, 1, 2, 1, 2, 0}), r.left_bank);
    EXPECT_EQ((Takes{{80, 0, 0, 0},
                     {330, 2, 2, 2},
                     {580, 4, 0, 0},
                     {830, 7, 1, 1},
                     {1080, 8, 2, 2},
                     {1330, 9, 0, 0}}),
              r.taken);
    EXPECT_EQ(4u, r.counters.at("frames_overwritten"));  // f1, f3, f5, f6
    EXPECT_EQ(10, r.admitted);
    EXPECT_EQ(4, r.discarded);
}

TEST(FrameBuffersPolicy, OnlyACompletelyCapturedFrameIsOverwritten) {
    const Record& r = g_record["overwrite_incomplete"];
    // f0 bank 0 at 0, only its left image complete at 50. f1 bank 1 at 60, complete at 70. f2
    // (80): f0 is older but not completely captured: f2 overwrites f1 in bank 1. f3 (90): f0
    // and f2 are both still being written: dropped, whatever the policy.
    EXPECT_EQ((Banks{0, 1, 1, -1}), r.left_bank);
    EXPECT_EQ(r.left_bank, r.right_bank);
    EXPECT_EQ((std::vector<std::string>{"L:F- R:W-", "L:FF R:WF", "L:FW R:WW", "L:FW R:WW"}),
              r.states);
    EXPECT_EQ(1u, r.counters.at("frames_overwritten"));
    EXPECT_EQ(1u, r.counters.at("frames_dropped_no_bank"));
}

TEST(FrameBuffersPolicy, ALostFrameFreesItsBanksOnceEveryCameraHasReported) {
    const Record& r = g_record["overflow"];
    // f0 bank 0 at 0; the left capture loses a line and reports at 50 (its bank is left full,
    // the right one still being written); the right capture reports at 70: both banks free at
    // once, the frame counted as dropped. f1 (100) takes bank 0 again, complete at 180, and is
    // the first frame handed on (at 180).
    EXPECT_EQ(
        (std::vector<std::string>{"L:W- R:W-", "L:F- R:W-", "L:-- R:--", "L:W- R:W-", "L:R- R:R-"}),
        r.states);
    EXPECT_EQ((Banks{0, 0}), r.left_bank);
    EXPECT_EQ((Takes{{180, 1, 0, 0}}), r.taken);
    EXPECT_EQ(1u, r.counters.at("frames_dropped_overflow"));
    EXPECT_EQ(1, r.discarded);
}

TEST(FrameBuffersPolicy, TriggerModeReservesOneTriggerPerFreeBankPair) {
    const Record& r = g_record["trigger"];
    // Two banks: two triggers at 0. Each sensor frame starts 50 cycles after its trigger and
    // at the earliest once the previous frame has been captured (80 cycles after its start):
    // f0 at 50 (ready 130), f1 at 130 (ready 210). The rectifier takes f0 at 130 and releases
    // it at 330: a bank pair is free that no trigger has claimed, trigger; f1 is taken at 330.
    // f2 starts at 380 (ready 460); 530: f1 released, trigger, f2 taken. f3 at 580 (ready 660);
    // 730: trigger, f3 taken. f4 at 780 (ready 860); 930: trigger, f4 taken. 1130: f4 released;
    // both pairs are free and one is claimed: the last trigger (the sensors take no more).
    EXPECT_EQ((std::vector<std::uint64_t>{0, 0, 330, 530, 730, 930, 1130}), r.triggers);
    EXPECT_EQ(
        (Takes{{130, 0, 0, 0}, {330, 1, 1, 1}, {530, 2, 0, 0}, {730, 3, 1, 1}, {930, 4, 0, 0}}),
        r.taken);
    EXPECT_EQ(0u, r.counters.count("frames_dropped_no_bank"));
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    FreeRunning drop_newest_2("drop_newest_2", "drop_newest", 2, 10, 100, 80, 250);
    FreeRunning overwrite_oldest_2("overwrite_oldest_2", "overwrite_oldest", 2, 10, 100, 80, 250);
    FreeRunning drop_newest_3("drop_newest_3", "drop_newest", 3, 10, 100, 80, 250);
    FreeRunning overwrite_oldest_3("overwrite_oldest_3", "overwrite_oldest", 3, 10, 100, 80, 250);

    Scripted incomplete("overwrite_incomplete", "overwrite_oldest", 2,
                        [](Scripted& s) {
                            s.vsync(0);
                            wait_until_cycle(50);
                            s.complete(0, 0, true);
                            wait_until_cycle(60);
                            s.vsync(1);
                            wait_until_cycle(70);
                            s.complete(0, 1, true);
                            s.complete(1, 1, true);
                            wait_until_cycle(80);
                            s.vsync(2);
                            wait_until_cycle(90);
                            s.vsync(3);
                        },
                        {50, 70, 80, 90});

    Scripted overflow("overflow", "drop_newest", 2,
                      [](Scripted& s) {
                          s.vsync(0);
                          wait_until_cycle(50);
                          s.complete(0, 0, false);
                          wait_until_cycle(70);
                          s.complete(1, 0, true);
                          wait_until_cycle(100);
                          s.vsync(1);
                          wait_until_cycle(180);
                          s.complete(0, 1, true);
                          s.complete(1, 1, true);
                      },
                      {10, 50, 70, 100, 180});
    // The rectifier of the overflow case: it must never be handed frame 0.
    struct Rectifier : sc_core::sc_module {
        Scripted& bench;
        explicit Rectifier(sc_core::sc_module_name n, Scripted& s) : sc_module(n), bench(s) {
            SC_HAS_PROCESS(Rectifier);
            SC_THREAD(run);
        }
        void run() {
            const FrameBuffers::Pair p = bench.buffers->wait_pair();
            bench.record.taken.push_back({now_cycle(), p.camera_frame, p.bank[0], p.bank[1]});
        }
    } overflow_rectifier("overflow_rectifier", overflow);

    // Trigger mode: the left capture's trigger thread (reserve, then pulse the trigger line), a
    // pair of sensors that take 5 frames, and the rectifier.
    struct Triggered : sc_core::sc_module {
        FrameBuffersConfig cfg;
        Stats stats;
        Tracer tracer;
        FrameBuffers buffers{"trigger_frame_buffers", cfg, 2, stats, tracer};
        Record& record = g_record["trigger"];
        std::vector<std::uint64_t> pending;  // triggers the sensors have not taken yet
        sc_core::sc_event triggered;
        explicit Triggered(sc_core::sc_module_name n) : sc_module(n) {
            SC_HAS_PROCESS(Triggered);
            SC_THREAD(trigger);
            SC_THREAD(sensors);
            SC_THREAD(rectifier);
        }
        void trigger() {
            while (true) {
                buffers.reserve();
                record.triggers.push_back(now_cycle());
                pending.push_back(now_cycle());
                triggered.notify(sc_core::SC_ZERO_TIME);
            }
        }
        void sensors() {
            for (int n = 0; n < 5; ++n) {
                while (pending.empty()) sc_core::wait(triggered);
                const std::uint64_t start = std::max(pending.front() + 50, now_cycle());
                pending.erase(pending.begin());
                wait_until_cycle(start);
                const int left = buffers.acquire(0, n, sc_core::sc_time_stamp());
                const int right = buffers.acquire(1, n, sc_core::sc_time_stamp());
                wait_until_cycle(start + 80);
                buffers.complete(0, n, left, true, sc_core::sc_time_stamp(),
                                 sc_core::sc_time_stamp());
                buffers.complete(1, n, right, true, sc_core::sc_time_stamp(),
                                 sc_core::sc_time_stamp());
            }
        }
        void rectifier() {
            while (true) {
                const FrameBuffers::Pair p = buffers.wait_pair();
                record.taken.push_back({now_cycle(), p.camera_frame, p.bank[0], p.bank[1]});
                sc_core::wait(sc_core::sc_time::from_value(200 * kCyclePs));
                buffers.release(0, p.bank[0]);
                buffers.release(1, p.bank[1]);
                record.counters = stats.counters();
            }
        }
    } triggered("trigger");

    sc_core::sc_start();
    return RUN_ALL_TESTS();
}
