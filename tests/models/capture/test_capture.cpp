// The capture block's timing (docs/timing.md, "Capture"): each case puts one Capture between a
// stub DVP source (a VSYNC, then four lines of 64 pixels at an 80 MHz pixel clock) and a stub
// AXI write target (one write channel of 8 bytes per PL cycle, each burst's response a fixed
// number of cycles after its data phase), with the FrameBuffers of one camera, a stub rectifier
// that takes the frame, and a stub processor on the AXI-Lite registers. The checks: the cycle
// each line crosses into the PL, the bursts it issues and when, the line FIFO (lines leave it
// at the end of their last data phase), the frame handed on at its last write response, and
// lines lost when the FIFO is full (the room decided after the crossing; queued lines flushed
// unwritten; the frame's bank freed), all against hand-computed cycles. All cases run in one
// elaboration; the checks run after sc_start as GoogleTest cases over what the run recorded.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "capture/capture.hpp"
#include "capture/capture_config.hpp"
#include "common/address_map.hpp"
#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/stream.hpp"
#include "common/tracer.hpp"
#include "frame_buffers/frame_buffers.hpp"
#include "models/bench.hpp"

namespace binofeat::model {
namespace {

// 64 x 4 pixels. The pixel clock is 80 MHz (12.5 ns); the PL clock 100 MHz (10 ns).
constexpr int kWidth = 64, kHeight = 4;
constexpr std::uint64_t kPixelPs = 12500, kCyclePs = 10000;
// The source: VSYNC at pixel clock 4 (50 ns, PL cycle 5), line y from pixel clock 10 + 100 y,
// its 64 beats back to back. Line y's last beat has been sampled at (74 + 100 y) x 12.5 ns =
// 925, 2175, 3425, 4675 ns: the PL edges at or after are 93, 218, 343, 468 (92.5, 217.5, ...
// rounded up).
constexpr std::uint64_t kVsyncPixel = 4, kFirstLinePixel = 10, kLinePixels = 100;
// The HP port: 8-byte beats, bursts of at most 4 beats (32 bytes): ceil(64 / 32) = 2 bursts
// per line.
constexpr unsigned kBeatBytes = 8, kBurstBeats = 4;
constexpr int kRegisterAccessCycles = 8;

struct Burst {
    std::uint64_t issued;  // the cycle the capture issued it
    std::uint64_t address;
    std::uint64_t data_end, response;
    bool operator==(const Burst& o) const {
        return issued == o.issued && address == o.address && data_end == o.data_end &&
               response == o.response;
    }
};
std::ostream& operator<<(std::ostream& os, const Burst& b) {
    return os << "{issued " << b.issued << ", address " << b.address << ", data until "
              << b.data_end << ", response " << b.response << "}";
}

struct Record {
    std::vector<Burst> bursts;
    std::uint64_t enabled = 0;             // cycle of the sensor-enable line
    std::vector<std::uint64_t> triggers;   // cycles of the trigger line
    std::vector<std::uint64_t> handed_on;  // cycles the rectifier got the frame
    std::uint64_t capture_start = 0, capture_end = 0;
    std::map<std::uint64_t, char> bank0;  // bank 0's state half a cycle after these cycles
    std::map<std::string, std::uint64_t> counters;
    std::uint64_t fifo_max = 0;
    std::uint64_t fifo_line_cycles = 0;  // the FIFO's level integrated over time
    std::uint32_t lost_lines_register = 0;
    bool bytes_match = false;  // DDR holds the lines written, byte for byte
};
std::map<std::string, Record> g_record;

struct Case {
    int cdc_cycles, fifo_lines;
    unsigned outstanding;
    std::uint64_t response_cycles;  // from a burst's end of data to its write response
    std::vector<std::uint64_t> samples;
};

std::uint8_t pixel(int x, int y) {
    return static_cast<std::uint8_t>(y * 64 + x);
}

// The DVP source (one camera frame).
struct Source : sc_core::sc_module {
    StreamInitiatorSocket cam2cap{"cam2cap"};
    std::vector<std::uint8_t> image;

    explicit Source(sc_core::sc_module_name n) : sc_module(n) {
        for (int y = 0; y < kHeight; ++y)
            for (int x = 0; x < kWidth; ++x) image.push_back(pixel(x, y));
        SC_HAS_PROCESS(Source);
        SC_THREAD(run);
    }
    static void wait_until_pixel(std::uint64_t pixel_cycle) {
        const sc_core::sc_time t = sc_core::sc_time::from_value(pixel_cycle * kPixelPs);
        if (t > sc_core::sc_time_stamp()) sc_core::wait(t - sc_core::sc_time_stamp());
    }
    void send(StreamTransfer& t) {
        t.beat_period = sc_core::sc_time::from_value(kPixelPs);
        sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
        cam2cap->b_transport(t, delay);
        if (!t.ok()) SC_REPORT_ERROR(name(), "the capture refused a transfer");
    }
    void run() {
        wait_until_pixel(kVsyncPixel);
        StreamTransfer vsync;
        vsync.kind = StreamTransfer::Kind::Vsync;
        send(vsync);
        for (int y = 0; y < kHeight; ++y) {
            wait_until_pixel(kFirstLinePixel + kLinePixels * static_cast<std::uint64_t>(y));
            StreamTransfer line;
            line.data = image.data() + y * kWidth;
            line.beats = kWidth;
            line.line = y;
            line.eol = true;
            line.eof = y == kHeight - 1;
            send(line);
        }
    }
};

// The HP port and the memory behind it, as a stub: one write channel that takes a beat per
// PL cycle, bursts served in arrival order; a burst's response `response_cycles` after its
// last beat.
struct Memory : sc_core::sc_module {
    tlm_utils::simple_target_socket<Memory> cap2ddr{"cap2ddr"};
    const Clock& pl;
    std::uint64_t response_cycles;
    std::uint64_t channel_free = 0;
    std::vector<std::uint8_t> bytes = std::vector<std::uint8_t>(2 * kWidth * kHeight, 0);
    std::vector<Burst>& bursts;

    Memory(sc_core::sc_module_name n, const Clock& clock, std::uint64_t response,
           std::vector<Burst>& log)
        : sc_module(n), pl(clock), response_cycles(response), bursts(log) {
        cap2ddr.register_b_transport(this, &Memory::b_transport);
    }
    void b_transport(tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
        const sc_core::sc_time now = sc_core::sc_time_stamp();
        const std::uint64_t issued = pl.edge_at_or_after(now + delay);
        AxiAttributes* attributes = nullptr;
        p.get_extension(attributes);
        const unsigned beats = attributes != nullptr
                                   ? attributes->beats
                                   : (p.get_data_length() + kBeatBytes - 1) / kBeatBytes;
        const std::uint64_t start = std::max(issued, channel_free), end = start + beats;
        channel_free = end;
        std::memcpy(bytes.data() + p.get_address(), p.get_data_ptr(), p.get_data_length());
        AxiTiming* timing = nullptr;
        p.get_extension(timing);
        if (timing != nullptr) timing->data_end = pl.at(end) - now;
        delay = pl.at(end + response_cycles) - now;
        bursts.push_back({issued, p.get_address(), end, end + response_cycles});
        p.set_response_status(tlm::TLM_OK_RESPONSE);
    }
};

using test::letter;

struct Bench : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<Bench> regs{"regs"};  // the processor's AXI-Lite master
    Record& record;
    Case c;
    Clock pl{100};
    Stats stats;
    Tracer tracer;
    FrameBuffersConfig banks;
    CaptureConfig cfg;
    AddressMap map;
    std::unique_ptr<FrameBuffers> buffers;
    std::unique_ptr<Capture> capture;
    std::unique_ptr<Source> source;
    std::unique_ptr<Memory> memory;

    Bench(sc_core::sc_module_name n, const Case& k)
        : sc_module(n), record(g_record[std::string(basename())]), c(k) {
        const std::string name = basename();
        cfg.cdc_cycles = c.cdc_cycles;
        cfg.fifo_lines = c.fifo_lines;
        map.frame_bytes = kWidth * kHeight;
        map.banks = banks.banks;
        AxiPort port;
        port.beat_bytes = kBeatBytes;
        port.max_beats = kBurstBeats;
        port.outstanding = c.outstanding;
        buffers = std::make_unique<FrameBuffers>(("frame_buffers_" + name).c_str(), banks, 1, stats,
                                                 tracer);
        // The left capture of a camera in trigger mode: it also drives the trigger line.
        capture = std::make_unique<Capture>(("capture_" + name).c_str(), 0, cfg, kWidth, true,
                                            kRegisterAccessCycles, port, pl, map, *buffers, stats,
                                            tracer);
        capture->on_enable = [this] { record.enabled = pl.now_edge(); };
        capture->on_trigger = [this] { record.triggers.push_back(pl.now_edge()); };
        source = std::make_unique<Source>(("source_" + name).c_str());
        memory = std::make_unique<Memory>(("memory_" + name).c_str(), pl, c.response_cycles,
                                          record.bursts);
        source->cam2cap.bind(capture->cam2cap);
        capture->cap2ddr.bind(memory->cap2ddr);
        regs.bind(capture->regs);
        SC_HAS_PROCESS(Bench);
        SC_THREAD(processor);
        SC_THREAD(rectifier);
        SC_THREAD(sample);
    }

    std::uint32_t register_access(tlm::tlm_command command, std::uint64_t address,
                                  std::uint32_t value) {
        tlm::tlm_generic_payload p;
        p.set_command(command);
        p.set_address(address);
        p.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
        p.set_data_length(4);
        p.set_streaming_width(4);
        p.set_byte_enable_ptr(nullptr);
        p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
        regs->b_transport(p, delay);
        sc_core::wait(delay);
        if (!p.is_response_ok()) SC_REPORT_ERROR(name(), "register access failed");
        return value;
    }
    // CTRL = 1 at cycle 0; LOST_LINES read back at 2000, when everything is over.
    void processor() {
        register_access(tlm::TLM_WRITE_COMMAND, 0x0, 1);
        pl.wait_until(2000);
        record.lost_lines_register = register_access(tlm::TLM_READ_COMMAND, 0x8, 0);
        record.counters = stats.counters();
        const auto fifo = stats.buffers().find(std::string(capture->basename()) + ".fifo");
        if (fifo != stats.buffers().end()) {
            record.fifo_max = fifo->second.max;
            record.fifo_line_cycles = static_cast<std::uint64_t>(fifo->second.weighted) / kCyclePs;
        }
        record.bytes_match = true;
        for (const Burst& b : record.bursts) {
            for (std::uint64_t a = b.address; a < b.address + kBurstBeats * kBeatBytes; ++a) {
                const int y = static_cast<int>(a / kWidth), x = static_cast<int>(a % kWidth);
                if (memory->bytes[a] != pixel(x, y)) record.bytes_match = false;
            }
        }
    }
    // Takes the frame when it is in DDR and frees its bank 100 cycles later.
    void rectifier() {
        const FrameBuffers::Pair p = buffers->wait_pair();
        record.handed_on.push_back(pl.now_edge());
        record.capture_start = pl.edge_at_or_after(p.capture_start[0]);
        record.capture_end = pl.edge_at_or_after(p.capture_end[0]);
        sc_core::wait(pl.at(100));
        buffers->release(0, p.bank[0]);
    }
    void sample() {
        for (const std::uint64_t cycle : c.samples) {
            const sc_core::sc_time t = pl.at(cycle) + pl.period() / 2.0;
            sc_core::wait(t - sc_core::sc_time_stamp());
            record.bank0[cycle] = letter(buffers->state(0, 0));
        }
    }
};

const std::map<std::string, Case> kCases = {
    // Fast writes: each line written long before the next arrives.
    {"timing", {2, 2, 8, 6, {4, 5, 483, 484, 583, 584}}},
    // One burst in flight and a slow response: line 0 leaves the FIFO while line 1 crosses.
    {"crossing", {10, 1, 1, 110, {558, 559}}},
    // One burst in flight and a slower response: the FIFO fills.
    {"overflow", {2, 2, 1, 300, {702, 703}}},
};

using Bursts = std::vector<Burst>;
using Cycles = std::vector<std::uint64_t>;
using States = std::map<std::uint64_t, char>;

TEST(CaptureTiming, EachLineCrossesThenGoesOutAsBackToBackBursts) {
    const Record& r = g_record["timing"];
    // Line y reaches the PL 2 cycles (capture.cdc_cycles) after the edge at or after its last
    // beat: 93 + 2 = 95, 220, 345, 470. Its two bursts are issued there together (8 may be
    // outstanding); the write channel takes the first in 4 cycles, the second in the next 4;
    // each response 6 cycles after its data: line 0 [95, 99) -> 105, [99, 103) -> 109.
    EXPECT_EQ((Bursts{{95, 0, 99, 105},
                      {95, 32, 103, 109},
                      {220, 64, 224, 230},
                      {220, 96, 228, 234},
                      {345, 128, 349, 355},
                      {345, 160, 353, 359},
                      {470, 192, 474, 480},
                      {470, 224, 478, 484}}),
              r.bursts);
    EXPECT_TRUE(r.bytes_match);
    // A line leaves the FIFO at the end of its last data phase (line 0 at 103), before the
    // next arrives: never more than one line in it, each for 8 cycles.
    EXPECT_EQ(1u, r.fifo_max);
    EXPECT_EQ(4u * 8u, r.fifo_line_cycles);
}

TEST(CaptureTiming, TheFrameIsHandedOnAtItsLastWriteResponse) {
    const Record& r = g_record["timing"];
    // The last burst's response at 484: the bank is ready then, and the rectifier takes it.
    // The capture's span: from its first write (95) to then.
    EXPECT_EQ((Cycles{484}), r.handed_on);
    EXPECT_EQ(95u, r.capture_start);
    EXPECT_EQ(484u, r.capture_end);
    // Bank 0: free until the VSYNC (cycle 5), written until 484, read from then until 584.
    EXPECT_EQ((States{{4, '-'}, {5, 'W'}, {483, 'W'}, {484, 'R'}, {583, 'R'}, {584, '-'}}),
              r.bank0);
    EXPECT_EQ(0u, r.counters.count(std::string("capture_timing.lost_lines")));
}

TEST(CaptureTiming, TheTriggerLineFiresOncePerFreeBankAndTheEnableAtTheEndOfTheAccess) {
    const Record& r = g_record["timing"];
    // CTRL = 1 written at 0 takes effect at the end of the 8-cycle access.
    EXPECT_EQ(8u, r.enabled);
    // Two free banks: two triggers at 0; the frame's bank is freed at 584: one more.
    EXPECT_EQ((Cycles{0, 0, 584}), r.triggers);
}

TEST(CaptureFifo, RoomIsDecidedAfterTheCrossing) {
    const Record& r = g_record["crossing"];
    // capture.cdc_cycles = 10, a FIFO of one line, one burst in flight, responses 110 cycles
    // after the data. Line 0 reaches the PL at 93 + 10 = 103: burst 0 [103, 107) -> 217; burst
    // 1 waits for that response: [217, 221) -> 331; line 0 leaves the FIFO at 221. Line 1's
    // last beat is sampled at 217.5 (FIFO full), but it reaches the PL at 218 + 10 = 228, when
    // line 0 has left: it is taken. Its bursts wait for line 0's last response: [331, 335) ->
    // 445, [445, 449) -> 559. Line 2 reaches the PL at 353 with line 1 still in the FIFO:
    // lost, and with it the frame; line 3 (478) is not written either.
    EXPECT_EQ(
        (Bursts{{103, 0, 107, 217}, {217, 32, 221, 331}, {331, 64, 335, 445}, {445, 96, 449, 559}}),
        r.bursts);
    EXPECT_EQ(2u, r.counters.at("capture_crossing.lost_lines"));
    // In the FIFO: line 0 from 103 to 221, line 1 from 228 to 449.
    EXPECT_EQ(1u, r.fifo_max);
    EXPECT_EQ((221u - 103u) + (449u - 228u), r.fifo_line_cycles);
    EXPECT_EQ(2u, r.lost_lines_register);
    EXPECT_EQ(1u, r.counters.at("capture_crossing.frames_aborted"));
    // The end of the frame waits for the last response of what was written (559): then the
    // bank is freed, the frame counted as lost, and never handed on.
    EXPECT_EQ((States{{558, 'W'}, {559, '-'}}), r.bank0);
    EXPECT_EQ(1u, r.counters.at("frames_dropped_overflow"));
    EXPECT_TRUE(r.handed_on.empty());
}

TEST(CaptureFifo, AFullFifoLosesTheFrameAndFlushesItsQueuedLines) {
    const Record& r = g_record["overflow"];
    // A FIFO of two lines, one burst in flight, responses 300 cycles after the data. Line 0 at
    // 95: [95, 99) -> 399, [399, 403) -> 703; it leaves the FIFO at 403. Line 1 (220) waits in
    // the FIFO behind it: two lines. Line 2 (345) finds it full: lost, the frame aborted;
    // line 3 (470) lost; line 1 flushed unwritten at 403: three lines lost, one written.
    EXPECT_EQ((Bursts{{95, 0, 99, 399}, {399, 32, 403, 703}}), r.bursts);
    EXPECT_EQ(2u, r.fifo_max);
    // Line 0 in the FIFO from 95 to 403, line 1 from 220 until it is flushed at 403.
    EXPECT_EQ((403u - 95u) + (403u - 220u), r.fifo_line_cycles);
    EXPECT_EQ(3u, r.counters.at("capture_overflow.lost_lines"));
    EXPECT_EQ(3u, r.lost_lines_register);
    EXPECT_EQ(1u, r.counters.at("frames_dropped_overflow"));
    // The bank is freed at line 0's last response.
    EXPECT_EQ((States{{702, 'W'}, {703, '-'}}), r.bank0);
    EXPECT_TRUE(r.handed_on.empty());
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    std::vector<std::unique_ptr<Bench>> benches;
    for (const auto& [name, c] : kCases)
        benches.push_back(std::make_unique<Bench>(name.c_str(), c));
    sc_core::sc_start();
    return RUN_ALL_TESTS();
}
