// The feature extractor's key-point emission times (docs/timing.md, "Feature extractor"), for
// the default model (FeatureExtractor, fed by stream transfers) and its cycle-level twin of the
// check mode (FeatureExtractorCycle, fed by clocked stream wires), on one bench each: a stub
// rectifier streams two 96 x 64 images back to back from cycle 10, one pixel per cycle; the
// extractor's record writes go through a stub that records their cycle on their way to a real
// MultiBuffer, four of whose five sections the bench holds, so that the second image waits for
// one. The image has two key points, found by the golden Extractor: every record and each
// section's close must be written at the cycle the documented rule gives by hand, in both
// models. All in one elaboration; the checks run after sc_start as GoogleTest cases over what
// the run recorded.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithm/extractor.hpp"
#include "common/clock.hpp"
#include "common/clock_tick.hpp"
#include "common/stats.hpp"
#include "common/stream.hpp"
#include "common/stream_wires.hpp"
#include "common/tracer.hpp"
#include "feature_extractor/feature_extractor.hpp"
#include "feature_extractor/feature_extractor_config.hpp"
#include "feature_extractor/feature_extractor_cycle.hpp"
#include "multi_buffer/multi_buffer.hpp"

namespace binofeat::model {
namespace {

constexpr int kWidth = 96, kHeight = 64;
constexpr int kPipelineCycles = 20;  // feature_extractor.pipeline_cycles
constexpr std::uint64_t kCyclePs = 10000;
constexpr std::uint64_t kStart = 10;  // the first image's first pixel is offered in cycle 10
// The bench frees a section for the second image at cycle 7000 and a half.
constexpr std::uint64_t kReleasePs = 7000 * kCyclePs + kCyclePs / 2;

// A grey image (200) with two dark paraboloid blobs of radius 6, at (34, 30) and (60, 33): the
// golden Extractor (default algo.* parameters) finds exactly these two key points (checked by
// TheImageHasTwoKeyPoints).
ImageU8 test_image() {
    ImageU8 img(kWidth, kHeight, 200);
    constexpr int r = 6;
    for (const auto& [cx, cy] : {std::pair{34, 30}, std::pair{60, 33}}) {
        for (int y = 0; y < kHeight; ++y) {
            for (int x = 0; x < kWidth; ++x) {
                const int d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
                if (d2 < r * r)
                    img.at(x, y) =
                        static_cast<std::uint8_t>(img.at(x, y) - 180 * (r * r - d2) / (r * r));
            }
        }
    }
    return img;
}

// One write on the multi buffer's write port: a record (x, y) into a slot, or a section's close
// with the number of records offered.
struct Write {
    std::uint64_t cycle;
    int section;
    bool close;
    int x, y;             // a record's
    std::uint32_t count;  // a close's
    bool operator==(const Write& o) const {
        return cycle == o.cycle && section == o.section && close == o.close && x == o.x &&
               y == o.y && count == o.count;
    }
};
std::ostream& operator<<(std::ostream& os, const Write& w) {
    os << "{" << w.cycle << ", section " << w.section;
    if (w.close) return os << ", close " << w.count << "}";
    return os << ", record (" << w.x << ", " << w.y << ")}";
}
Write record_at(std::uint64_t cycle, int section, int x, int y) {
    return {cycle, section, false, x, y, 0};
}
Write close_at(std::uint64_t cycle, int section, std::uint32_t count) {
    return {cycle, section, true, 0, 0, count};
}

struct Result {
    std::vector<Write> writes;
    std::vector<Feature> records;
    std::uint64_t stall_ps = 0, busy_ps = 0;
};
std::map<std::string, Result> g_result;  // "default", "cycle"
std::vector<Feature> g_golden;           // binofeat::extract on the image

// Between the extractor's fe2mb and the multi buffer's: records each write and its cycle.
struct WritePort : sc_core::sc_module {
    tlm_utils::simple_target_socket<WritePort> fe2mb{"fe2mb"};
    tlm_utils::simple_initiator_socket<WritePort> to_multi_buffer{"to_multi_buffer"};
    const MultiBuffer& mb;
    Result& result;

    WritePort(sc_core::sc_module_name n, const MultiBuffer& m, Result& r)
        : sc_module(n), mb(m), result(r) {
        fe2mb.register_b_transport(this, &WritePort::b_transport);
    }
    void b_transport(tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
        const sc_core::sc_time t = sc_core::sc_time_stamp() + delay;
        const std::uint64_t cycle = t.value() / kCyclePs;
        if (t.value() % kCyclePs != 0) SC_REPORT_ERROR(name(), "a write between clock edges");
        const std::uint64_t a = p.get_address();
        if (a >= mb.control_base()) {
            std::uint32_t count = 0;
            std::memcpy(&count, p.get_data_ptr(), 4);
            result.writes.push_back(
                close_at(cycle, static_cast<int>((a - mb.control_base()) / 4), count));
        } else {
            Feature f;
            std::memcpy(static_cast<void*>(&f), p.get_data_ptr(), sizeof f);
            result.writes.push_back(
                record_at(cycle, static_cast<int>(a / mb.section_bytes()), f.x, f.y));
            result.records.push_back(f);
        }
        to_multi_buffer->b_transport(p, delay);
    }
};

// The match executor's place: holds four of the five sections from cycle 0 (as if it were
// still reading them) and frees section 0 at kReleasePs. It reads nothing.
struct Holder : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<Holder> mb2me{"mb2me"};
    MultiBuffer& mb;
    Holder(sc_core::sc_module_name n, MultiBuffer& m) : sc_module(n), mb(m) {
        mb2me.bind(mb.mb2me);
        SC_HAS_PROCESS(Holder);
        SC_THREAD(run);
    }
    void run() {
        for (int s = 0; s < 4; ++s) mb.acquire(100 + s, 0);
        sc_core::wait(sc_core::sc_time::from_value(kReleasePs));
        mb.release(0);
    }
};

// The rectifier in front of the default model: frame 0's left then right image, a row per
// stream transfer, each as soon as the previous one has been taken.
struct StreamSource : sc_core::sc_module {
    StreamInitiatorSocket rect2fe{"rect2fe"};
    const ImageU8& image;
    StreamSource(sc_core::sc_module_name n, const ImageU8& img) : sc_module(n), image(img) {
        SC_HAS_PROCESS(StreamSource);
        SC_THREAD(run);
    }
    void run() {
        sc_core::wait(sc_core::sc_time::from_value(kStart * kCyclePs));
        for (int camera = 0; camera < 2; ++camera) {
            for (int y = 0; y < kHeight; ++y) {
                StreamTransfer t;
                t.data = image.row(y);
                t.beats = kWidth;
                t.camera = camera;
                t.line = y;
                t.sof = y == 0;
                t.eol = true;
                t.eof = y == kHeight - 1;
                t.beat_period = sc_core::sc_time::from_value(kCyclePs);
                t.status = StreamTransfer::Status::Incomplete;
                sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
                rect2fe->b_transport(t, delay);
                if (!t.ok()) SC_REPORT_ERROR(name(), "the extractor refused a row");
            }
        }
    }
};

// The rectifier in front of the twin: the same two images on clocked wires from cycle 10, a
// beat held until it has moved (TVALID and TREADY high in a cycle, seen at the next edge).
struct WireSource : sc_core::sc_module {
    StreamWires wires;
    const ImageU8& image;
    const Clock& pl;
    const ClockTick& clock;
    long beat = 0;  // the beat on the wires: camera x 64 x 96 + y x 96 + x
    WireSource(sc_core::sc_module_name n, const ImageU8& img, const Clock& p, const ClockTick& k)
        : sc_module(n), image(img), pl(p), clock(k) {
        SC_HAS_PROCESS(WireSource);
        SC_METHOD(step);
        sensitive << clock.posedge_event();
        dont_initialize();
    }
    void step() {
        constexpr long kBeats = 2L * kWidth * kHeight;
        if (wires.valid.read() && wires.ready.read()) ++beat;
        if (pl.now_edge() < kStart || beat >= kBeats) {
            wires.valid.write(false);
            return;
        }
        const int camera = static_cast<int>(beat / (kWidth * kHeight));
        const int y = static_cast<int>(beat / kWidth % kHeight),
                  x = static_cast<int>(beat % kWidth);
        wires.valid.write(true);
        wires.data.write(image.at(x, y));
        wires.sof.write(y == 0 && x == 0);
        wires.eol.write(x == kWidth - 1);
        wires.eof.write(x == kWidth - 1 && y == kHeight - 1);
        wires.frame.write(0);
        wires.camera.write(camera);
        wires.line.write(y);
        wires.column.write(x);
    }
};

struct Bench {
    Clock pl{100};
    Stats stats;
    Tracer tracer;
    FeatureExtractorConfig cfg;
    ExtractorParams algorithm;
    std::unique_ptr<MultiBuffer> mb;
    std::unique_ptr<WritePort> port;
    std::unique_ptr<Holder> holder;
    std::unique_ptr<FeatureExtractor> extractor;
    std::unique_ptr<FeatureExtractorCycle> twin;
    std::unique_ptr<StreamSource> stream_source;
    std::unique_ptr<ClockTick> clock;
    std::unique_ptr<WireSource> wire_source;
    std::string name, block;

    Bench(const std::string& kind, const ImageU8& image) : name(kind) {
        cfg.pipeline_cycles = kPipelineCycles;
        mb = std::make_unique<MultiBuffer>(("multi_buffer_" + name).c_str(), 1024, true, stats,
                                           tracer, [](ImageFeatures&&) {});
        port = std::make_unique<WritePort>(("write_port_" + name).c_str(), *mb, g_result[name]);
        port->to_multi_buffer.bind(mb->fe2mb);
        holder = std::make_unique<Holder>(("holder_" + name).c_str(), *mb);
        block = "feature_extractor_" + name;
        if (name == "default") {
            extractor = std::make_unique<FeatureExtractor>(block.c_str(), cfg, kWidth, kHeight,
                                                           algorithm, pl, *mb, stats, tracer);
            stream_source = std::make_unique<StreamSource>("stream_source", image);
            stream_source->rect2fe.bind(extractor->rect2fe(0));
            extractor->fe2mb.bind(port->fe2mb);
        } else {
            clock = std::make_unique<ClockTick>("pl_clock", pl.period());
            wire_source = std::make_unique<WireSource>("wire_source", image, pl, *clock);
            twin = std::make_unique<FeatureExtractorCycle>(
                block.c_str(), cfg, kWidth, kHeight, algorithm, pl, *clock,
                std::vector<StreamWires*>{&wire_source->wires}, *mb, stats, tracer);
            twin->fe2mb.bind(port->fe2mb);
        }
    }
    void collect() {
        Result& r = g_result[name];
        const auto stalls = stats.stalls().find(block);
        if (stalls != stats.stalls().end() && stalls->second.count("multi_buffer"))
            r.stall_ps = stalls->second.at("multi_buffer");
        r.busy_ps = stats.activities().at(block).total_ps();
    }
};

// Image A (left) from cycle 10, rows back to back: row y starts at 10 + 96 y. A key point (x,
// y) is complete when pixel (x + 28, y + 28) enters, in cycle row_start(y + 28) + x + 28, and
// leaves 20 cycles later; the record is written then, or at the end of row y + 28 (its start +
// 96) if that is later. The image ends 20 cycles after its last pixel has entered (the end of
// cycle row_start(63) + 95).
//   (34, 30): row 58 starts at 10 + 5,568 = 5,578; due 5,578 + 34 + 28 + 20 = 5,660, before the
//             row's end, 5,578 + 96 = 5,674: written at 5,674.
//   (60, 33): row 61 starts at 10 + 5,856 = 5,866; due 5,866 + 60 + 28 + 20 = 5,974 (after the
//             row's end, 5,962): written at 5,974.
//   close:    row 63 starts at 10 + 6,048 = 6,058; its last pixel has entered at 6,154: 6,174.
// Image A gets section 4 (the bench holds 0..3) at once. Image B (right) is offered at 6,154,
// when no section is free: it waits until the bench frees section 0 at 7,000.5, and starts at
// the next edge, 7,001: row y at 7,001 + 96 y.
//   (34, 30): 7,001 + 5,568 + 96 = 12,665.   (60, 33): 7,001 + 5,856 + 108 = 12,965.
//   close:    7,001 + 6,048 + 96 + 20 = 13,165.
const std::vector<Write> kExpected = {
    record_at(5674, 4, 34, 30),  record_at(5974, 4, 60, 33),  close_at(6174, 4, 2),
    record_at(12665, 0, 34, 30), record_at(12965, 0, 60, 33), close_at(13165, 0, 2),
};

TEST(FeatureExtractorImage, TheImageHasTwoKeyPoints) {
    ASSERT_EQ(2u, g_golden.size());
    EXPECT_EQ(34, g_golden[0].x);
    EXPECT_EQ(30, g_golden[0].y);
    EXPECT_EQ(60, g_golden[1].x);
    EXPECT_EQ(33, g_golden[1].y);
    // The reach the model uses is the documented one: BRIEF +-24 plus the 9 x 9 box +-4.
    EXPECT_EQ(28, Extractor::emit_delay_rows());
}

TEST(FeatureExtractorDefault, RecordsAreWrittenAtTheDocumentedCycles) {
    EXPECT_EQ(kExpected, g_result["default"].writes);
}

TEST(FeatureExtractorTwin, RecordsAreWrittenAtTheDocumentedCycles) {
    EXPECT_EQ(kExpected, g_result["cycle"].writes);
}

TEST(FeatureExtractorBothModels, TheRecordsAreTheGoldenOnes) {
    const std::vector<Feature> both = {g_golden[0], g_golden[1], g_golden[0], g_golden[1]};
    EXPECT_EQ(both, g_result["default"].records);
    EXPECT_EQ(both, g_result["cycle"].records);
}

TEST(FeatureExtractorBothModels, TheWaitForASectionIsAStallAndTheRestIsBusy) {
    // Image B offered at 6,154, the section granted at 7,000.5: a stall of 846.5 cycles. Busy:
    // each image's 64 x 96 pixels entering plus the 20-cycle drain after it.
    for (const char* kind : {"default", "cycle"}) {
        EXPECT_EQ(8465u * 1000u, g_result[kind].stall_ps) << kind;
        EXPECT_EQ(2u * (64u * 96u + 20u) * kCyclePs, g_result[kind].busy_ps) << kind;
    }
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    const binofeat::ImageU8 image = test_image();
    g_golden = binofeat::extract(image, binofeat::ExtractorParams{});
    Bench fast("default", image), cycle("cycle", image);
    // The twin's clock never stops: run to cycle 20,000, well after the second image's end.
    sc_core::sc_start(sc_core::sc_time::from_value(20000 * kCyclePs));
    fast.collect();
    cycle.collect();
    return RUN_ALL_TESTS();
}
