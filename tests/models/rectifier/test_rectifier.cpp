// The rectifier's timing (docs/timing.md, "Rectifier"; the default model, one lane): each case
// puts one Rectifier between the FrameBuffers of two cameras (one frame captured at cycle 100),
// a stub memory target on its AXI read master (a burst's data back after its beats, its
// response 10 cycles later, no contention) and a stub extractor on its stream output that takes
// one pixel per cycle. The checks, against hand-computed cycles: when each source row and LUT
// row is read, when each output row starts, when each bank is freed, and the LUT traffic, for an
// identity map (a plain copy), and for a real map (each output row reads two source rows) with
// its LUT on chip (rectifier.map=lut_bram) or in DDR (lut_ddr) with a LUT FIFO of four rows and
// of one. All cases run in one elaboration; the checks run after sc_start as GoogleTest cases
// over what the run recorded.
#include <gtest/gtest.h>
#include <tlm_utils/simple_target_socket.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithm/rectify.hpp"
#include "common/address_map.hpp"
#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/stream.hpp"
#include "common/tracer.hpp"
#include "frame_buffers/frame_buffers.hpp"
#include "models/bench.hpp"
#include "rectifier/rectifier.hpp"
#include "rectifier/rectifier_config.hpp"

namespace binofeat::model {
namespace {

// 64 x 8 images, two cameras. A source row is 64 bytes: one burst of 8 beats (8-byte beats,
// 16 at most), back 8 + 10 = 18 cycles after it is issued. A LUT entry holds two fields of
// lut_field_bits(64, 8, 4) = 11 bits (63 << 4 = 1008 < 2^10, and a sign): 3 bytes; a LUT row is
// 64 x 3 = 192 bytes: bursts of 128 (16 beats) and 64 bytes (8 beats), outstanding together,
// the row back max(16, 8) + 10 = 26 cycles after it is issued.
constexpr int kWidth = 64, kHeight = 8, kFracBits = 4;
constexpr std::uint64_t kLatency = 10;
constexpr std::uint64_t kCaptured = 100;  // both images in DDR, handed to the rectifier
constexpr std::uint64_t kFrameBytes = kWidth * kHeight;
constexpr std::uint64_t kLutBytes = kWidth * kHeight * 3;

struct Read {
    std::uint64_t issued, address;
    unsigned bytes;
    bool operator==(const Read& o) const {
        return issued == o.issued && address == o.address && bytes == o.bytes;
    }
    bool operator<(const Read& o) const {
        return issued != o.issued ? issued < o.issued : address < o.address;
    }
};
std::ostream& operator<<(std::ostream& os, const Read& r) {
    return os << "{" << r.issued << ", 0x" << std::hex << r.address << std::dec << ", " << r.bytes
              << "}";
}
struct Row {
    std::uint64_t start;
    int camera, line;
    bool sof, eof;
    bool operator==(const Row& o) const {
        return start == o.start && camera == o.camera && line == o.line && sof == o.sof &&
               eof == o.eof;
    }
};
std::ostream& operator<<(std::ostream& os, const Row& r) {
    return os << "{" << r.start << ", camera " << r.camera << " line " << r.line
              << (r.sof ? " sof" : "") << (r.eof ? " eof" : "") << "}";
}

struct Record {
    std::vector<Read> rows, lut;  // source-row bursts and LUT bursts, by issue cycle
    std::vector<Row> out;
    std::map<std::uint64_t, std::string> banks;  // bank 0 of each camera, half a cycle after
    std::uint64_t lut_bytes_read = 0, lut_wait_cycles = 0;
    nlohmann::ordered_json figures;
    bool pixels_match = true;                       // every row as the golden remap_row gives it
    std::vector<std::vector<std::uint8_t>> pixels;  // each output row's
};
std::map<std::string, Record> g_record;

// What the worker threads expect of the frame (RectifierBase::use_expected).
enum class Expected {
    none,
    marked,       // the camera images as in DDR; rectified images of a mark (kMark) instead
    marked_wrong  // the same, but the left camera image differs from DDR's in row 3
};
constexpr std::uint8_t kMark = 0xA5;

struct Case {
    bool real_map;
    std::string where;  // rectifier.map
    int lut_fifo_rows;
    std::vector<std::uint64_t> samples;
    Expected expected = Expected::none;
};

std::uint8_t pixel(int camera, int x, int y) {
    const int v = x + 16 * y;
    return static_cast<std::uint8_t>(camera == 0 ? v : 255 - v);
}

// Output row y reads source rows y and y + 1 half and half (src_y = y + 0.5), the last row
// reads itself: not an identity, and it needs two source rows for every row but the last.
RectifyMap half_row_map() {
    RectifyMap m = RectifyMap::identity(kWidth, kHeight, kFracBits);
    for (int y = 0; y + 1 < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
            m.src_y[static_cast<std::size_t>(y * kWidth + x)] += 1 << (kFracBits - 1);
    return m;
}

// The memory behind the HP port: the two cameras' bank 0 hold their images, anything else
// (the LUTs) reads as zeros. No contention: each burst's timing is its own.
struct Memory : sc_core::sc_module {
    tlm_utils::simple_target_socket<Memory> rect2ddr{"rect2ddr"};
    const Clock& pl;
    const AddressMap& map;
    std::vector<std::uint8_t> bytes;
    Record& record;

    Memory(sc_core::sc_module_name n, const Clock& clock, const AddressMap& m, Record& r)
        : sc_module(n), pl(clock), map(m), bytes(m.frames_bytes(), 0), record(r) {
        for (int c = 0; c < 2; ++c)
            for (int y = 0; y < kHeight; ++y)
                for (int x = 0; x < kWidth; ++x)
                    bytes[map.bank(c, 0) + static_cast<std::uint64_t>(y * kWidth + x)] =
                        pixel(c, x, y);
        rect2ddr.register_b_transport(this, &Memory::b_transport);
    }
    void b_transport(tlm::tlm_generic_payload& p, sc_core::sc_time& delay) {
        const sc_core::sc_time now = sc_core::sc_time_stamp();
        const std::uint64_t issued = pl.edge_at_or_after(now + delay);
        AxiAttributes* attributes = nullptr;
        p.get_extension(attributes);
        const unsigned beats = attributes != nullptr ? attributes->beats : 1;
        const std::uint64_t a = p.get_address();
        const Read read{issued, a, p.get_data_length()};
        if (a >= AddressMap::kLutBase) {
            std::memset(p.get_data_ptr(), 0, p.get_data_length());
            record.lut.push_back(read);
        } else {
            std::memcpy(p.get_data_ptr(), bytes.data() + a, p.get_data_length());
            record.rows.push_back(read);
        }
        AxiTiming* timing = nullptr;
        p.get_extension(timing);
        if (timing != nullptr) timing->data_end = pl.at(issued + beats) - now;
        delay = pl.at(issued + beats + kLatency) - now;
        p.set_response_status(tlm::TLM_OK_RESPONSE);
    }
};

// The extractor's input: one pixel per cycle, never stalls.
struct ExtractorInput : sc_core::sc_module {
    StreamTargetSocket<ExtractorInput> rect2fe{"rect2fe", this, &ExtractorInput::stream};
    const Clock& pl;
    Record& record;
    const RectifyMap* maps[2];
    ImageU8 source[2];

    ExtractorInput(sc_core::sc_module_name n, const Clock& clock, Record& r, const RectifyMap* m[2])
        : sc_module(n), pl(clock), record(r), maps{m[0], m[1]} {
        for (int c = 0; c < 2; ++c) {
            source[c] = ImageU8(kWidth, kHeight);
            for (int y = 0; y < kHeight; ++y)
                for (int x = 0; x < kWidth; ++x) source[c].at(x, y) = pixel(c, x, y);
        }
    }
    void stream(int, StreamTransfer& t, sc_core::sc_time& delay) {
        sc_core::wait(delay);
        delay = sc_core::SC_ZERO_TIME;
        const std::uint64_t start = pl.now_edge();
        record.out.push_back({start, t.camera, t.line, t.sof, t.eof});
        record.pixels.emplace_back(t.data, t.data + t.beats);
        std::vector<std::uint8_t> expected(kWidth);
        remap_row(source[t.camera], *maps[t.camera], t.line, expected.data());
        if (t.beats != kWidth || std::memcmp(expected.data(), t.data, kWidth) != 0)
            record.pixels_match = false;
        pl.wait_until(start + t.beats);
        t.status = StreamTransfer::Status::Ok;
    }
};

using test::letter;

struct Bench : sc_core::sc_module {
    Record& record;
    Case c;
    Clock pl{100};
    Stats stats;
    Tracer tracer;
    FrameBuffersConfig banks;
    RectifierConfig cfg;
    AddressMap map;
    RectifyMap maps_storage[2];
    std::unique_ptr<FrameBuffers> buffers;
    std::unique_ptr<Rectifier> rectifier;
    std::unique_ptr<Memory> memory;
    std::unique_ptr<ExtractorInput> extractor;
    std::shared_ptr<const ExpectedImage> expected_[2];

    Bench(sc_core::sc_module_name n, const Case& k)
        : sc_module(n), record(g_record[std::string(basename())]), c(k) {
        const std::string name = basename();
        cfg.line_buffer_lines = 4;
        cfg.frac_bits = kFracBits;
        cfg.map = c.where;
        cfg.lut_fifo_rows = c.lut_fifo_rows;
        map.frame_bytes = kFrameBytes;
        map.banks = banks.banks;
        map.lut_bytes = kLutBytes;
        AxiPort port;  // 8-byte beats, 16 beats, 8 outstanding
        for (auto& m : maps_storage)
            m = c.real_map ? half_row_map() : RectifyMap::identity(kWidth, kHeight, kFracBits);
        const RectifyMap* maps[2] = {&maps_storage[0], &maps_storage[1]};
        buffers = std::make_unique<FrameBuffers>(("frame_buffers_" + name).c_str(), banks, 2, stats,
                                                 tracer);
        rectifier = std::make_unique<Rectifier>(("rectifier_" + name).c_str(), cfg, kWidth, kHeight,
                                                2, 1, port, pl, map, *buffers, maps, stats, tracer);
        memory = std::make_unique<Memory>(("memory_" + name).c_str(), pl, map, record);
        extractor =
            std::make_unique<ExtractorInput>(("extractor_" + name).c_str(), pl, record, maps);
        if (c.expected != Expected::none) {
            for (int camera = 0; camera < 2; ++camera) {
                auto x = std::make_shared<ExpectedImage>();
                ImageU8 image = extractor->source[camera];
                if (c.expected == Expected::marked_wrong && camera == 0) image.at(5, 3) ^= 1;
                x->camera = std::make_shared<const ImageU8>(std::move(image));
                x->rectified = std::make_shared<const ImageU8>(kWidth, kHeight, kMark);
                expected_[camera] = x;
            }
            rectifier->use_expected(
                [this](int camera, int n) { return n == 0 ? expected_[camera] : nullptr; });
        }
        rectifier->rect2ddr.bind(memory->rect2ddr);
        rectifier->rect2fe(0).bind(extractor->rect2fe);
        SC_HAS_PROCESS(Bench);
        SC_THREAD(captures);
        SC_THREAD(sample);
    }
    // Frame 0 of both cameras in bank 0, completely captured at cycle 100.
    void captures() {
        const int left = buffers->acquire(0, 0, sc_core::SC_ZERO_TIME);
        const int right = buffers->acquire(1, 0, sc_core::SC_ZERO_TIME);
        pl.wait_until(kCaptured);
        buffers->complete(0, 0, left, true, sc_core::SC_ZERO_TIME, sc_core::sc_time_stamp());
        buffers->complete(1, 0, right, true, sc_core::SC_ZERO_TIME, sc_core::sc_time_stamp());
    }
    void sample() {
        for (const std::uint64_t cycle : c.samples) {
            sc_core::wait(pl.at(cycle) + pl.period() / 2.0 - sc_core::sc_time_stamp());
            record.banks[cycle] =
                std::string(1, letter(buffers->state(0, 0))) + "/" + letter(buffers->state(1, 0));
        }
        pl.wait_until(5000);  // long after the frame
        record.lut_bytes_read = stats.counter("rectifier.lut_bytes_read");
        record.lut_wait_cycles = stats.counter("rectifier.lut_wait_cycles");
        record.figures = rectifier->map_figures();
        std::sort(record.rows.begin(), record.rows.end());
        std::sort(record.lut.begin(), record.lut.end());
    }
};

const std::map<std::string, Case> kCases = {
    {"identity", {false, "lut_ddr", 4, {391, 392, 903, 904}}},
    {"lut_bram", {true, "lut_bram", 4, {409, 410, 921, 922}}},
    {"lut_ddr", {true, "lut_ddr", 4, {409, 410, 921, 922}}},
    {"lut_ddr_one_row", {true, "lut_ddr", 1, {487, 488, 1207, 1208}}},
    {"expected", {true, "lut_bram", 4, {}, Expected::marked}},
    {"expected_wrong", {true, "lut_bram", 4, {}, Expected::marked_wrong}},
    {"expected_identity", {false, "lut_bram", 4, {}, Expected::marked}},
};

using Reads = std::vector<Read>;
using Rows = std::vector<Row>;
using States = std::map<std::uint64_t, std::string>;

// The 16 output rows (left image, then right), row k starting at first + period x k.
Rows rows(std::uint64_t first, std::uint64_t period) {
    Rows out;
    for (int k = 0; k < 2 * kHeight; ++k) {
        const int y = k % kHeight;
        out.push_back({first + period * static_cast<std::uint64_t>(k), k / kHeight, y, y == 0,
                       y == kHeight - 1});
    }
    return out;
}
// Source row reads: left row r at left[r], right row r at right[r].
Reads row_reads(const std::vector<std::uint64_t>& left, const std::vector<std::uint64_t>& right) {
    Reads out;
    for (int r = 0; r < kHeight; ++r) {
        out.push_back({left[static_cast<std::size_t>(r)], static_cast<std::uint64_t>(r * kWidth),
                       static_cast<unsigned>(kWidth)});
    }
    for (int r = 0; r < kHeight; ++r) {
        out.push_back({right[static_cast<std::size_t>(r)],
                       2 * kFrameBytes + static_cast<std::uint64_t>(r * kWidth),
                       static_cast<unsigned>(kWidth)});
    }
    std::sort(out.begin(), out.end());
    return out;
}
// LUT row g (image g / 8: left, right, left of the next frame) read at issued[g]: its two
// bursts.
Reads lut_reads(const std::vector<std::uint64_t>& issued) {
    Reads out;
    for (std::size_t g = 0; g < issued.size(); ++g) {
        const std::uint64_t camera = (g / kHeight) % 2, y = g % kHeight;
        const std::uint64_t base = AddressMap::kLutBase + camera * kLutBytes + y * 192;
        out.push_back({issued[g], base, 128});
        out.push_back({issued[g], base + 128, 64});
    }
    std::sort(out.begin(), out.end());
    return out;
}

TEST(RectifierIdentity, RowsFollowTheirSourceRowsBackToBack) {
    const Record& r = g_record["identity"];
    // The pair is handed over at 100. Left rows 0..3 are read one after the other (100, 118,
    // 136, 154) until the 4-row line buffer is full. Output row 0 needs only source row 0
    // (back at 118): rows 118 + 64 k, back to back, the right image straight after the left.
    // Each row's end frees its source row: source row r + 4 is read when output row r ends,
    // 182 + 64 r (left rows 4..7: 182, 246, 310, 374; right rows 0..7: 438 ... 886).
    EXPECT_EQ(rows(118, 64), r.out);
    EXPECT_EQ(row_reads({100, 118, 136, 154, 182, 246, 310, 374},
                        {438, 502, 566, 630, 694, 758, 822, 886}),
              r.rows);
    EXPECT_TRUE(r.pixels_match);
    // No table is read for an identity map.
    EXPECT_TRUE(r.lut.empty());
    EXPECT_EQ(0u, r.lut_bytes_read);
    EXPECT_EQ("identity", r.figures["map"]);
    EXPECT_EQ(0u, r.figures["on_chip_bits"].get<std::uint64_t>());
}

TEST(RectifierIdentity, ABankIsFreedWhenItsLastRowHasArrived) {
    // Left row 7 read at 374, back at 392; right row 7 at 886, back at 904.
    EXPECT_EQ((States{{391, "R/R"}, {392, "-/R"}, {903, "-/R"}, {904, "-/-"}}),
              g_record["identity"].banks);
}

TEST(RectifierLut, OnChipTheMapCostsOnlyItsSourceRows) {
    const Record& r = g_record["lut_bram"];
    // Output row y needs source rows y and y + 1: row 0 starts when source row 1 is back (136),
    // then rows back to back, 136 + 64 k. Source row r + 4 is read when output row r ends
    // (200 + 64 r): left 4..7 at 200, 264, 328, 392 (the bank freed at 410); right rows from
    // 456 on, 64 apart (the bank freed at 904 + 18 = 922).
    EXPECT_EQ(rows(136, 64), r.out);
    EXPECT_EQ(row_reads({100, 118, 136, 154, 200, 264, 328, 392},
                        {456, 520, 584, 648, 712, 776, 840, 904}),
              r.rows);
    EXPECT_EQ((States{{409, "R/R"}, {410, "-/R"}, {921, "-/R"}, {922, "-/-"}}), r.banks);
    EXPECT_TRUE(r.pixels_match);
    EXPECT_TRUE(r.lut.empty());
    EXPECT_EQ(0u, r.lut_bytes_read);
    // The two tables on chip: 64 x 8 x 3 bytes each, in bits.
    EXPECT_EQ(2u * kLutBytes * 8u, r.figures["on_chip_bits"].get<std::uint64_t>());
    EXPECT_EQ(kLutBytes, r.figures["lut_bytes_per_camera"].get<std::uint64_t>());
}

TEST(RectifierLut, InDdrAFourRowFifoHidesTheTable) {
    const Record& r = g_record["lut_ddr"];
    // The LUT engine starts at 0, before any frame: LUT rows 0..3 at 0, 26, 52, 78 (the FIFO is
    // full at 104). Then LUT row g + 4 is read when output row g ends (200 + 64 g), long before
    // row g + 4 starts: the rows as with the table on chip, no wait. 16 rows consumed and 4
    // more fetched ahead (the next frame's left rows 0..3): 20 x 192 = 3,840 bytes.
    EXPECT_EQ(rows(136, 64), r.out);
    EXPECT_EQ(g_record["lut_bram"].rows, r.rows);
    std::vector<std::uint64_t> lut = {0, 26, 52, 78};
    for (std::uint64_t g = 0; g < 16; ++g) lut.push_back(200 + 64 * g);
    EXPECT_EQ(lut_reads(lut), r.lut);
    EXPECT_EQ(20u * 192u, r.lut_bytes_read);
    EXPECT_EQ(0u, r.lut_wait_cycles);
    EXPECT_TRUE(r.pixels_match);
    // On chip only the FIFO: 4 rows of 192 bytes.
    EXPECT_EQ(4u * 192u * 8u, r.figures["on_chip_bits"].get<std::uint64_t>());
}

TEST(RectifierLut, InDdrAOneRowFifoAddsItsFetchToEveryRow) {
    const Record& r = g_record["lut_ddr_one_row"];
    // LUT row 0 at 0 (back at 26); row 0 starts at 136 (its source rows). LUT row g + 1 can
    // only be fetched when row g has ended: 26 cycles of wait before every later row, a row
    // every 64 + 26 = 90 cycles: 136 + 90 k. 17 LUT rows read (row 16 ahead): 3,264 bytes;
    // 15 x 26 = 390 cycles waited.
    EXPECT_EQ(rows(136, 90), r.out);
    std::vector<std::uint64_t> lut = {0};
    for (std::uint64_t g = 0; g < 16; ++g) lut.push_back(200 + 90 * g);
    EXPECT_EQ(lut_reads(lut), r.lut);
    EXPECT_EQ(17u * 192u, r.lut_bytes_read);
    EXPECT_EQ(15u * 26u, r.lut_wait_cycles);
    // Source row r + 4 is read when output row r ends (200 + 90 r): left 4..7 at 200, 290,
    // 380, 470 (the bank freed at 488); right 0..7 from 560, 90 apart (freed at 1190 + 18).
    EXPECT_EQ(row_reads({100, 118, 136, 154, 200, 290, 380, 470},
                        {560, 650, 740, 830, 920, 1010, 1100, 1190}),
              r.rows);
    EXPECT_EQ((States{{487, "R/R"}, {488, "-/R"}, {1207, "-/R"}, {1208, "-/-"}}), r.banks);
    EXPECT_TRUE(r.pixels_match);
}

// The worker threads' rectified rows are taken while the source rows read from DDR equal the
// camera image they were worked out from (here marked, to tell them from remap_row's), and the
// timing is the same either way.
TEST(RectifierExpected, RowsAreTakenWhileTheSourceRowsAreAsExpected) {
    const Record& r = g_record["expected"];
    EXPECT_EQ(g_record["lut_bram"].out, r.out);
    EXPECT_EQ(g_record["lut_bram"].rows, r.rows);
    ASSERT_EQ(2u * kHeight, r.pixels.size());
    for (const auto& row : r.pixels) EXPECT_EQ(std::vector<std::uint8_t>(kWidth, kMark), row);
}

// Left row 3 differs from the expected camera image: output rows 0 and 1 (source rows 0..2)
// are the expected ones, row 2 (source rows 2 and 3) and every later row of the image are
// remap_row's of what DDR holds; the right image is as expected again.
TEST(RectifierExpected, FromTheFirstSourceRowThatDiffersTheRowsAreRemapped) {
    const Record& r = g_record["expected_wrong"];
    ASSERT_EQ(2u * kHeight, r.pixels.size());
    const std::vector<std::uint8_t> mark(kWidth, kMark);
    const RectifyMap map = half_row_map();
    ImageU8 source(kWidth, kHeight);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) source.at(x, y) = pixel(0, x, y);
    for (int y = 0; y < kHeight; ++y) {
        std::vector<std::uint8_t> remapped(kWidth);
        remap_row(source, map, y, remapped.data());
        EXPECT_EQ(y < 2 ? mark : remapped, r.pixels[static_cast<std::size_t>(y)]) << "row " << y;
    }
    for (int y = kHeight; y < 2 * kHeight; ++y)
        EXPECT_EQ(mark, r.pixels[static_cast<std::size_t>(y)]) << "right row " << y - kHeight;
}

// An identity map copies what DDR holds, whatever is expected.
TEST(RectifierExpected, AnIdentityMapCopiesTheSourceRows) {
    const Record& r = g_record["expected_identity"];
    EXPECT_TRUE(r.pixels_match);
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
