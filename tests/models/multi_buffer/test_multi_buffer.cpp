// The multi buffer's sections through three frames (docs/timing.md, "Multi buffer"): a stub
// extractor on the write port (fe2mb) and a stub match executor on the read port (mb2me) drive
// one binocular MultiBuffer of four-record sections at given PL cycles. The checks: each
// section's state (free -> writing -> full -> reading -> free) sampled half a cycle after the
// cycles things happen, the sections a frame is matched from (RL, RR and the previous left as
// RP), the extractor's wait for a free section when all five are taken, the records past a
// section's capacity not written and counted as dropped, and that an access takes no time of
// its own. All in one elaboration; the checks run after sc_start as GoogleTest cases over what
// the run recorded.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "multi_buffer/multi_buffer.hpp"

namespace binofeat::model {
namespace {

constexpr std::uint64_t kCyclePs = 10000;  // the PL clock, 100 MHz
constexpr int kCapacity = 4;               // records per section (algo.max_records)

std::uint64_t now_cycle() {
    return sc_core::sc_time_stamp().value() / kCyclePs;
}
void wait_until_cycle(std::uint64_t cycle) {
    const sc_core::sc_time t = sc_core::sc_time::from_value(cycle * kCyclePs);
    if (t > sc_core::sc_time_stamp()) sc_core::wait(t - sc_core::sc_time_stamp());
}

struct Acquired {
    std::uint64_t cycle;
    int section;
    bool operator==(const Acquired& o) const { return cycle == o.cycle && section == o.section; }
};
std::ostream& operator<<(std::ostream& os, const Acquired& a) {
    return os << "{" << a.cycle << ", section " << a.section << "}";
}
struct Matched {
    std::uint64_t cycle;
    int rl, rr, rp;
    bool operator==(const Matched& o) const {
        return cycle == o.cycle && rl == o.rl && rr == o.rr && rp == o.rp;
    }
};
std::ostream& operator<<(std::ostream& os, const Matched& m) {
    return os << "{" << m.cycle << ", RL " << m.rl << ", RR " << m.rr << ", RP " << m.rp << "}";
}

std::vector<Acquired> g_acquired;               // the extractor's sections, in image order
std::vector<Matched> g_matched;                 // the match executor's frames
std::map<std::uint64_t, std::string> g_states;  // by sampled cycle
std::vector<std::uint32_t> g_counts;            // control words read (RL, RR of each frame)
std::vector<int> g_frame0_right_x;              // x of the records read back from frame 0's RR
std::vector<bool> g_stored;                     // write_record's answer for each record offered
std::vector<ImageFeatures> g_written;           // what the multi buffer handed on at each close
std::uint64_t g_records_dropped = 0;
bool g_accesses_take_no_time = true;

char letter(MultiBuffer::State s) {
    switch (s) {
        case MultiBuffer::State::Free:
            return '-';
        case MultiBuffer::State::Writing:
            return 'W';
        case MultiBuffer::State::Full:
            return 'F';
        case MultiBuffer::State::Reading:
            return 'R';
    }
    return '?';
}

struct Bench : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<Bench> fe2mb{"fe2mb"}, mb2me{"mb2me"};
    Stats stats;
    Tracer tracer;
    MultiBuffer mb{"multi_buffer", kCapacity,
                   true,           stats,
                   tracer,         [](ImageFeatures&& f) { g_written.push_back(std::move(f)); }};

    explicit Bench(sc_core::sc_module_name n) : sc_module(n) {
        fe2mb.bind(mb.fe2mb);
        mb2me.bind(mb.mb2me);
        SC_HAS_PROCESS(Bench);
        SC_THREAD(extractor);
        SC_THREAD(match_executor);
        SC_THREAD(sample);
    }

    // An image: its section at `start`, one record every 10 cycles from start + 10 (x =
    // `first_x`, `first_x` + 1, ...), the close 10 cycles after the last.
    void image(int frame, int camera, std::uint64_t start, int records, int first_x) {
        wait_until_cycle(start);
        const int s = mb.acquire(frame, camera);
        g_acquired.push_back({now_cycle(), s});
        std::uint32_t offered = 0;
        std::uint64_t t = now_cycle();
        for (int i = 0; i < records; ++i) {
            t += 10;
            wait_until_cycle(t);
            Feature f;
            f.x = first_x + i;
            f.y = frame;
            const sc_core::sc_time before = sc_core::sc_time_stamp();
            g_stored.push_back(write_record(fe2mb, mb, s, offered, f, mb.section_records()));
            if (sc_core::sc_time_stamp() != before) g_accesses_take_no_time = false;
        }
        wait_until_cycle(t + 10);
        close_section(fe2mb, mb, s, offered);
    }

    void extractor() {
        image(0, 0, 10, 3, 100);   // section at 10, records at 20, 30, 40, closed at 50
        image(0, 1, 60, 6, 200);   // records at 70 .. 120 (two past the capacity), closed at 130
        image(1, 0, 140, 2, 300);  // closed at 170
        image(1, 1, 180, 1, 400);  // closed at 200
        image(2, 0, 210, 1, 500);  // closed at 230
        image(2, 1, 240, 1, 600);  // no section free at 240: waits
        g_records_dropped = stats.counter("records_dropped");
    }

    void match_executor() {
        // Frame k is matched from 130, 300 and 500 to 300, 500 and 600 (a slow matcher).
        const std::uint64_t done[] = {300, 500, 600};
        for (int k = 0; k < 3; ++k) {
            const MultiBuffer::FrameSections f = mb.wait_frame(k);
            g_matched.push_back({now_cycle(), f.rl, f.rr, f.rp});
            std::uint32_t count = 0;
            for (const int s : {f.rl, f.rr}) {
                const sc_core::sc_time before = sc_core::sc_time_stamp();
                access_multi_buffer(mb2me, tlm::TLM_READ_COMMAND,
                                    mb.control_base() + 4 * static_cast<std::uint64_t>(s), &count,
                                    4);
                g_counts.push_back(count);
                const std::vector<Feature> records = read_section(mb2me, mb, s);
                if (sc_core::sc_time_stamp() != before) g_accesses_take_no_time = false;
                if (k == 0 && s == f.rr) {
                    for (const Feature& r : records) g_frame0_right_x.push_back(r.x);
                }
            }
            wait_until_cycle(done[k]);
            // After matching frame k, RP and RR are freed; RL becomes the next frame's RP.
            if (f.rp >= 0) mb.release(f.rp);
            mb.release(f.rr);
        }
    }

    void sample() {
        for (const std::uint64_t c :
             {5, 10, 50, 60, 130, 140, 170, 200, 230, 240, 300, 320, 500, 600}) {
            sc_core::wait(sc_core::sc_time::from_value(c * kCyclePs + kCyclePs / 2) -
                          sc_core::sc_time_stamp());
            std::string s;
            for (int i = 0; i < kSections; ++i) s += letter(mb.state(i));
            g_states[c] = s;
        }
    }
};

using States = std::map<std::uint64_t, std::string>;

TEST(MultiBuffer, SectionStatesThroughThreeFrames) {
    // '-' free, 'W' writing, 'F' full, 'R' reading, sections 0..4. The ring hands out sections
    // 0, 1, 2, 3, 4 in turn. 130: frame 0's right image closed: RL 0 and RR 1 are read. 300:
    // frame 0 matched: RR 1 freed (frame 0 has no RP), RL 0 kept as frame 1's RP; frame 1 is
    // read from 2 and 3; the waiting extractor takes 1 at once. 500: frame 1 matched: RP 0 and
    // RR 3 freed, frame 2 read from 4 and 1 with RP 2. 600: RP 2 and RR 1 freed.
    EXPECT_EQ((States{{5, "-----"},
                      {10, "W----"},
                      {50, "F----"},
                      {60, "FW---"},
                      {130, "RR---"},
                      {140, "RRW--"},
                      {170, "RRF--"},
                      {200, "RRFF-"},
                      {230, "RRFFF"},
                      {240, "RRFFF"},
                      {300, "RWRRF"},
                      {320, "RFRRF"},
                      {500, "-RR-R"},
                      {600, "----R"}}),
              g_states);
}

TEST(MultiBuffer, FramesAreMatchedFromTheirSectionsAndThePreviousLeft) {
    // Frame 0 when its right image is closed (130); frames 1 and 2 when the matcher asks
    // (their images were complete at 200 and 320).
    EXPECT_EQ((std::vector<Matched>{{130, 0, 1, -1}, {300, 2, 3, 0}, {500, 4, 1, 2}}), g_matched);
}

TEST(MultiBuffer, TheExtractorWaitsForAFreeSection) {
    // The sixth image asks at 240, when every section is taken, and gets section 1 when the
    // matcher frees it at 300.
    EXPECT_EQ((std::vector<Acquired>{{10, 0}, {60, 1}, {140, 2}, {180, 3}, {210, 4}, {300, 1}}),
              g_acquired);
}

TEST(MultiBuffer, RecordsPastTheCapacityAreDroppedAndCounted) {
    // Frame 0's right image offers 6 records to a section of 4: the first 4 are written, the
    // last 2 not; the close reports 6 offered, so 2 are dropped.
    EXPECT_EQ((std::vector<bool>{true, true, true,                      // frame 0 left
                                 true, true, true, true, false, false,  // frame 0 right
                                 true, true, true, true, true}),
              g_stored);
    EXPECT_EQ(2u, g_records_dropped);
    ASSERT_EQ(6u, g_written.size());
    EXPECT_EQ(4u, g_written[1].features.size());
    EXPECT_EQ(2u, g_written[1].dropped);
    EXPECT_EQ(0u, g_written[0].dropped);
    // The control word holds the records stored: RL 3, RR 4 (frame 0), 2, 1 (frame 1), 1, 1.
    EXPECT_EQ((std::vector<std::uint32_t>{3, 4, 2, 1, 1, 1}), g_counts);
    EXPECT_EQ((std::vector<int>{200, 201, 202, 203}), g_frame0_right_x);
}

TEST(MultiBuffer, AccessesTakeNoCyclesOfTheirOwn) {
    EXPECT_TRUE(g_accesses_take_no_time);
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    Bench bench("bench");
    sc_core::sc_start();
    return RUN_ALL_TESTS();
}
