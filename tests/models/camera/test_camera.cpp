// The camera's timing (docs/timing.md, "Camera"): each case drives one Camera directly (its
// sensor-enable and trigger lines at given pixel-clock cycles, a DVP sink in place of the capture
// block) and compares the cycle of every VSYNC and every line with the times computed by hand
// from the parameters. Trigger mode, for both kinds of sensor: one that exposes the next frame
// while it reads out the previous one (camera.overlapped_exposure=true) and one that exposes only
// once the readout is over (false). Free running: a frame every frame period from the enable, the
// period set by the blanking or by camera.fps, one or two pixels per clock, and lines sent on time
// whether the capture takes the frame or not (DVP has no back-pressure). All cases run in one
// elaboration; the checks run after sc_start as GoogleTest cases over what the run recorded.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "camera/camera_config.hpp"
#include "common/stats.hpp"
#include "common/stream.hpp"
#include "common/tracer.hpp"

namespace binofeat::model {
namespace {

// The sensor of every case: 16x8 pixels, one per clock at 100 MHz (10 ns per cycle), 4 cycles of
// horizontal and 2 lines of vertical blanking.
constexpr int kWidth = 16, kHeight = 8, kHblank = 4, kVblank = 2;
constexpr double kPclkMhz = 100;
constexpr std::uint64_t kPclkPs = 10000;
// Line period 16 + 4 = 20 cycles; frame period 20 x (8 + 2) = 200; a frame's last pixel has
// left 7 x 20 + 16 = 156 cycles after its VSYNC.
constexpr std::uint64_t kFramePeriod = 200, kReadout = 156;

struct Case {
    bool overlapped;
    std::uint64_t exposure;  // pclk cycles (camera.exposure_us = exposure / 100)
    std::uint64_t enable;    // cycle of the sensor-enable line
    std::vector<std::uint64_t> triggers;
};

// One line as the sink saw it: the cycle its first beat was valid, the cycle its last beat had
// been sampled, and whether it carried pixels (a frame the capture does not take carries none).
struct Line {
    int frame, line;
    std::uint64_t start, end;
    bool data;
    bool operator==(const Line& o) const {
        return frame == o.frame && line == o.line && start == o.start && end == o.end &&
               data == o.data;
    }
};
std::ostream& operator<<(std::ostream& os, const Line& l) {
    return os << "{frame " << l.frame << " line " << l.line << ": " << l.start << ".." << l.end
              << (l.data ? "" : " no data") << "}";
}

std::map<std::string, std::vector<std::uint64_t>> g_vsync;  // VSYNC cycles, by case
std::map<std::string, std::vector<Line>> g_lines;           // every line, by case
std::map<std::string, std::uint64_t> g_frame_period;        // the camera's, by case
std::map<std::string, int> g_input_end;                     // frames sent when the input ended
int g_off_edge = 0;  // VSYNCs and line starts and ends not on a pixel-clock edge

class BlankFrames : public FrameSource {
  public:
    explicit BlankFrames(int frames) : frames_(frames), image_(kWidth, kHeight, 0) {}
    int width() const override { return kWidth; }
    int height() const override { return kHeight; }
    int cameras() const override { return 1; }
    const ImageU8& frame(int, int) override { return image_; }
    bool has_frame(int n) override { return n < frames_; }
    std::string describe() const override { return "blank"; }

  private:
    int frames_;
    ImageU8 image_;
};

// Takes the DVP stream as a capture block does (a line returns once its beats have been
// sampled) and records the cycle of each VSYNC and line. It answers a VSYNC of a frame in
// `unwanted` as a capture without a free bank does (the frame is not taken).
struct Sink : sc_core::sc_module {
    StreamTargetSocket<Sink> cam2cap{"cam2cap", this, &Sink::stream};
    std::vector<std::uint64_t>& vsync;
    std::vector<Line>& lines;
    std::set<int> unwanted;

    Sink(sc_core::sc_module_name n, std::vector<std::uint64_t>& v, std::vector<Line>& l,
         std::set<int> not_taken = {})
        : sc_module(n), vsync(v), lines(l), unwanted(std::move(not_taken)) {}

    static std::uint64_t cycle(const sc_core::sc_time& t) {
        if (t.value() % kPclkPs != 0) ++g_off_edge;
        return t.value() / kPclkPs;
    }
    void stream(int, StreamTransfer& t, sc_core::sc_time& delay) {
        t.status = StreamTransfer::Status::Ok;
        if (t.kind == StreamTransfer::Kind::Vsync) {
            vsync.push_back(cycle(sc_core::sc_time_stamp() + delay));
            t.wanted = unwanted.count(t.frame) == 0;
            return;
        }
        const std::uint64_t start = cycle(sc_core::sc_time_stamp() + delay);
        sc_core::wait(delay + t.beat_period * t.beats);
        delay = sc_core::SC_ZERO_TIME;
        lines.push_back(
            {t.frame, t.line, start, cycle(sc_core::sc_time_stamp()), t.data != nullptr});
    }
};

// Raises the sensor enable and pulses the trigger line at the case's cycles.
struct Driver : sc_core::sc_module {
    Camera& camera;
    Case c;

    Driver(sc_core::sc_module_name n, Camera& sensor, Case k) : sc_module(n), camera(sensor), c(k) {
        SC_HAS_PROCESS(Driver);
        SC_THREAD(enable);
        SC_THREAD(trigger);
    }
    static void wait_until(std::uint64_t cycle) {
        const sc_core::sc_time t = sc_core::sc_time::from_value(cycle * kPclkPs);
        if (t > sc_core::sc_time_stamp()) sc_core::wait(t - sc_core::sc_time_stamp());
    }
    void enable() {
        wait_until(c.enable);
        camera.enable();
    }
    void trigger() {
        for (const std::uint64_t t : c.triggers) {
            wait_until(t);
            camera.trigger();
        }
    }
};

struct Bench {
    std::string name;
    CameraConfig cfg;
    BlankFrames frames;
    std::unique_ptr<Camera> camera;
    std::unique_ptr<Sink> sink;
    std::unique_ptr<Driver> driver;

    Bench(const std::string& case_name, const Case& c, Stats& stats, Tracer& tracer)
        : name(case_name), frames(static_cast<int>(c.triggers.size())) {
        cfg.mode = "trigger";
        cfg.pclk_mhz = kPclkMhz;
        cfg.hblank = kHblank;
        cfg.vblank = kVblank;
        cfg.exposure_us = static_cast<double>(c.exposure) / kPclkMhz;
        cfg.overlapped_exposure = c.overlapped;
        camera = std::make_unique<Camera>(("camera_" + name).c_str(), 0, cfg, kWidth, kHeight,
                                          frames, stats, tracer);
        sink = std::make_unique<Sink>(("sink_" + name).c_str(), g_vsync[name], g_lines[name]);
        driver = std::make_unique<Driver>(("driver_" + name).c_str(), *camera, c);
        camera->cam2cap.bind(sink->cam2cap);
    }
};

// Each case twice, once per kind of sensor (`_sequential`: camera.overlapped_exposure=false).
const std::map<std::string, Case> kCases = {
    // Exposure (50) shorter than the readout (156); the second trigger comes while frame 0 is
    // still being read out, the third when the sensor is idle.
    {"short_overlapped", {true, 50, 0, {0, 100, 500}}},
    {"short_sequential", {false, 50, 0, {0, 100, 500}}},
    // Exposure (300) longer than the readout and the frame period; the second trigger comes
    // while frame 0 is being read out (until 300 + 156 = 456).
    {"long_overlapped", {true, 300, 0, {0, 400}}},
    {"long_sequential", {false, 300, 0, {0, 400}}},
    // The SoC's start: every bank triggers the sensor before it is enabled (at 100).
    {"queued_short_overlapped", {true, 50, 100, {0, 0, 0}}},
    {"queued_short_sequential", {false, 50, 100, {0, 0, 0}}},
    {"queued_long_overlapped", {true, 300, 100, {0, 0, 0}}},
    {"queued_long_sequential", {false, 300, 100, {0, 0, 0}}},
    // The presets' steady state: each trigger finds the sensor idle.
    {"idle_overlapped", {true, 50, 0, {0, 1000}}},
    {"idle_sequential", {false, 50, 0, {0, 1000}}},
};

using Starts = std::vector<std::uint64_t>;

TEST(CameraTrigger, FramePeriodAsComputed) {
    for (const auto& [name, c] : kCases) EXPECT_EQ(kFramePeriod, g_frame_period[name]) << name;
}

TEST(Camera, EveryTransferIsOnAPixelClockEdge) {
    EXPECT_EQ(0, g_off_edge);
}

TEST(CameraTrigger, ExposureShorterThanReadout) {
    // Overlapped: frame 0 at 0 + 50; frame 1 exposed from its trigger (100 + 50 = 150) but held
    // to frame 0's start + the frame period, 50 + 200; frame 2 at 500 + 50.
    EXPECT_EQ((Starts{50, 50 + kFramePeriod, 550}), g_vsync["short_overlapped"]);
    // Sequential: frame 1 exposed from the end of frame 0's readout, 50 + 156 = 206, to 256;
    // frame 2's trigger (500) comes after frame 1's readout (256 + 156 = 412): 550.
    EXPECT_EQ((Starts{50, 50 + kReadout + 50, 550}), g_vsync["short_sequential"]);
}

TEST(CameraTrigger, ExposureLongerThanReadout) {
    // Overlapped: frame 0 at 300; frame 1 exposed from its trigger at 400, during frame 0's
    // readout: 400 + 300 = 700 (after 300 + 200).
    EXPECT_EQ((Starts{300, 700}), g_vsync["long_overlapped"]);
    // Sequential: frame 1 exposed from 300 + 156 = 456: 756.
    EXPECT_EQ((Starts{300, 300 + kReadout + 300}), g_vsync["long_sequential"]);
}

TEST(CameraTrigger, TriggersBeforeTheEnableWaitForIt) {
    // Three triggers at 0, the sensor enabled at 100. Overlapped, short exposure: 100 + 50 =
    // 150, then one frame period apart (the exposures fit in the readouts).
    EXPECT_EQ((Starts{150, 150 + kFramePeriod, 150 + 2 * kFramePeriod}),
              g_vsync["queued_short_overlapped"]);
    // Sequential: each exposure after the previous readout: 150, 150 + 156 + 50 = 356,
    // 356 + 156 + 50 = 562 (later than the frame period allows, 350 and 556).
    EXPECT_EQ((Starts{150, 356, 562}), g_vsync["queued_short_sequential"]);
    // Overlapped, exposure (300) longer than the frame period: the pixels integrate one frame
    // at a time, so each exposure starts at the previous frame's VSYNC: 400, 700, 1000.
    EXPECT_EQ((Starts{400, 700, 1000}), g_vsync["queued_long_overlapped"]);
    // Sequential: 400, 400 + 156 + 300 = 856, 856 + 156 + 300 = 1312.
    EXPECT_EQ((Starts{400, 856, 1312}), g_vsync["queued_long_sequential"]);
}

TEST(CameraTrigger, AnIdleSensorIsTheSameInBothKinds) {
    EXPECT_EQ((Starts{50, 1050}), g_vsync["idle_overlapped"]);
    EXPECT_EQ((Starts{50, 1050}), g_vsync["idle_sequential"]);
}

// Line y of a frame that starts at `vsync`: HREF from vsync + y x `line_period` for `active`
// pixel clocks, its last beat sampled at the end of them.
std::vector<Line> frame_lines(int frame, std::uint64_t vsync, std::uint64_t line_period,
                              std::uint64_t active, bool data = true) {
    std::vector<Line> lines;
    for (int y = 0; y < kHeight; ++y) {
        const std::uint64_t start = vsync + static_cast<std::uint64_t>(y) * line_period;
        lines.push_back({frame, y, start, start + active, data});
    }
    return lines;
}
std::vector<Line> concat(std::vector<std::vector<Line>> frames) {
    std::vector<Line> all;
    for (const auto& f : frames) all.insert(all.end(), f.begin(), f.end());
    return all;
}

TEST(CameraTrigger, LinesFollowTheVsyncOneLinePeriodApart) {
    // Frames at 50 and 1050 (above); line y at VSYNC + 20 y, its 16 pixels until + 16.
    EXPECT_EQ(concat({frame_lines(0, 50, 20, 16), frame_lines(1, 1050, 20, 16)}),
              g_lines["idle_overlapped"]);
}

// Free running: the enable at `enable_ps`, `frames` frames of input.
struct FreeCase {
    std::uint64_t enable_ps;
    int frames;
    double fps = 0;
    int pixels_per_clock = 1;
    std::set<int> unwanted = {};
};

const std::map<std::string, FreeCase> kFreeCases = {
    // Enabled on the edge of cycle 30.
    {"free", {30 * kPclkPs, 3}},
    // camera.fps asks for 100 MHz / 350 = 285,714.29 frames per second: longer than the
    // blanking's period, so it sets the period.
    {"free_fps", {30 * kPclkPs, 3, kPclkMhz * 1e6 / 350}},
    // A 16-bit bus: two pixels per clock.
    {"free_two_pixels", {30 * kPclkPs, 3, 0, 2}},
    // The capture takes frame 1 (it has no bank for it): the sensor sends it all the same.
    {"free_unwanted", {30 * kPclkPs, 3, 0, 1, {1}}},
    // Enabled 4 ns after the edge of cycle 30.
    {"free_between_edges", {30 * kPclkPs + 4000, 2}},
};

struct FreeBench : sc_core::sc_module {
    CameraConfig cfg;
    BlankFrames frames;
    std::unique_ptr<Camera> camera;
    std::unique_ptr<Sink> sink;
    std::uint64_t enable_ps;

    FreeBench(sc_core::sc_module_name n, const FreeCase& c, Stats& stats, Tracer& tracer)
        : sc_module(n), frames(c.frames), enable_ps(c.enable_ps) {
        const std::string name = basename();
        cfg.mode = "free_running";
        cfg.pclk_mhz = kPclkMhz;
        cfg.hblank = kHblank;
        cfg.vblank = kVblank;
        cfg.fps = c.fps;
        cfg.pixels_per_clock = c.pixels_per_clock;
        camera = std::make_unique<Camera>(("camera_" + name).c_str(), 0, cfg, kWidth, kHeight,
                                          frames, stats, tracer);
        camera->on_input_end = [name](int sent) { g_input_end[name] = sent; };
        sink = std::make_unique<Sink>(("sink_" + name).c_str(), g_vsync[name], g_lines[name],
                                      c.unwanted);
        camera->cam2cap.bind(sink->cam2cap);
        SC_HAS_PROCESS(FreeBench);
        SC_THREAD(enable);
    }
    void enable() {
        sc_core::wait(sc_core::sc_time::from_value(enable_ps));
        camera->enable();
    }
};

TEST(CameraFreeRunning, AFrameEveryFramePeriodFromTheEnable) {
    // Frame period 20 x (8 + 2) = 200: VSYNC at 30, 230, 430; line y at VSYNC + 20 y for 16
    // pixel clocks. The input has three frames: the camera stops after them.
    EXPECT_EQ(200u, g_frame_period["free"]);
    EXPECT_EQ((Starts{30, 230, 430}), g_vsync["free"]);
    EXPECT_EQ(concat({frame_lines(0, 30, 20, 16), frame_lines(1, 230, 20, 16),
                      frame_lines(2, 430, 20, 16)}),
              g_lines["free"]);
    EXPECT_EQ(3, g_input_end["free"]);
}

TEST(CameraFreeRunning, TheFrameRateLimitLengthensTheFramePeriod) {
    // pclk / fps = 350 > 200: VSYNC at 30, 380, 730; the lines keep their line period.
    EXPECT_EQ(350u, g_frame_period["free_fps"]);
    EXPECT_EQ((Starts{30, 380, 730}), g_vsync["free_fps"]);
    EXPECT_EQ(concat({frame_lines(0, 30, 20, 16), frame_lines(1, 380, 20, 16),
                      frame_lines(2, 730, 20, 16)}),
              g_lines["free_fps"]);
}

TEST(CameraFreeRunning, TwoPixelsPerClockHalveTheActiveLine) {
    // ceil(16 / 2) = 8 pclk of HREF + 4 of blanking = 12; frame period 12 x 10 = 120: VSYNC at
    // 30, 150, 270; a line's 16 beats, two per pclk, take 8 pclk.
    EXPECT_EQ(120u, g_frame_period["free_two_pixels"]);
    EXPECT_EQ((Starts{30, 150, 270}), g_vsync["free_two_pixels"]);
    EXPECT_EQ(
        concat({frame_lines(0, 30, 12, 8), frame_lines(1, 150, 12, 8), frame_lines(2, 270, 12, 8)}),
        g_lines["free_two_pixels"]);
}

TEST(CameraFreeRunning, AFrameTheCaptureDoesNotTakeIsSentOnTime) {
    // The same times as "free"; frame 1's lines carry no pixels.
    EXPECT_EQ((Starts{30, 230, 430}), g_vsync["free_unwanted"]);
    EXPECT_EQ(concat({frame_lines(0, 30, 20, 16), frame_lines(1, 230, 20, 16, false),
                      frame_lines(2, 430, 20, 16)}),
              g_lines["free_unwanted"]);
}

TEST(CameraFreeRunning, AnEnableBetweenEdgesStartsAtTheNextEdge) {
    // Enabled at 304 ns: the first frame at the edge of cycle 31, then 231.
    EXPECT_EQ((Starts{31, 231}), g_vsync["free_between_edges"]);
    EXPECT_EQ(concat({frame_lines(0, 31, 20, 16), frame_lines(1, 231, 20, 16)}),
              g_lines["free_between_edges"]);
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    Stats stats;
    Tracer tracer;
    std::vector<std::unique_ptr<Bench>> benches;
    for (const auto& [name, c] : kCases) {
        benches.push_back(std::make_unique<Bench>(name, c, stats, tracer));
    }
    std::vector<std::unique_ptr<FreeBench>> free_benches;
    for (const auto& [name, c] : kFreeCases) {
        free_benches.push_back(std::make_unique<FreeBench>(name.c_str(), c, stats, tracer));
    }
    sc_core::sc_start();
    for (const auto& bench : benches) {
        g_frame_period[bench->name] = bench->camera->frame_period_pclk();
    }
    for (const auto& bench : free_benches) {
        g_frame_period[bench->basename()] = bench->camera->frame_period_pclk();
    }
    return RUN_ALL_TESTS();
}
