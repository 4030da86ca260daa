// The match executor's FSM timing (docs/timing.md, "Match executor"; the cycle contract in
// models/match_executor/match_executor.hpp): per frame, for each iteration of g = min(N, left
// records still to match) queries, LOAD g cycles, RUNNING max(|RR|, |RP|) + core_latency,
// TRANSPORT one cycle per enabled core (g per enabled kind; a passing result is written into the
// Tx FIFO in its cycle and waits while the FIFO is full), CLEAR clear_cycles; with the left-right
// check a reverse pass over the right points comes first (LOAD g, RUNNING |RL| + core_latency,
// TRANSPORT g, CLEAR). Frame k starts when its images are complete and frame k-1 is done.
//
// Each case runs twice, on the default model (MatchExecutor) and on its check-mode twin
// (MatchExecutorCycle, clocked by a ClockTick), each on a bench of its own: a stub extractor
// writes the key-point records through the write port of a real MultiBuffer and closes the
// sections at given cycles, a stub DMA drains the Tx FIFO, a stub processor reads CORES and
// programs LEFT_RIGHT. Both models must give the frame spans computed by hand below. Every
// record is the same key point, so every core that has a candidate finds it at distance 0 and
// its result passes the reset thresholds (distance <= 0, |yL - yR| <= 0, 0 <= xL - xR <= 0).
// The checks run after sc_start, as GoogleTest cases over what the runs recorded.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/clock_tick.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "io/results.hpp"
#include "match_executor/match_executor.hpp"
#include "match_executor/match_executor_config.hpp"
#include "match_executor/match_executor_cycle.hpp"
#include "multi_buffer/multi_buffer.hpp"
#include "tx_fifo/tx_fifo.hpp"

namespace binofeat::model {
namespace {

constexpr double kPlMhz = 100;
constexpr std::uint64_t kPlPs = 10000;  // one PL cycle
constexpr int kRegisterAccessCycles = 8;
constexpr int kSectionRecords = 64;

// One frame's input: records in the left and the right section, and the cycle at which the stub
// extractor closes both (the frame's images are complete).
struct FrameInput {
    int left, right;
    std::uint64_t ready;
};

struct MatchCase {
    MatchExecutorConfig config;
    bool binocular;
    bool left_right;
    int fifo_depth;
    std::uint64_t drain_from;      // the stub DMA's first pop
    std::uint64_t drain_interval;  // cycles from one pop to the next (0: as soon as a word is in)
    std::vector<FrameInput> frames;
};

MatchExecutorConfig executor_config(int cores, int core_latency, int clear_cycles) {
    MatchExecutorConfig config;
    config.cores = cores;
    config.core_latency = core_latency;
    config.clear_cycles = clear_cycles;
    return config;
}

// clang-format off
// Fields: executor_config(cores, core_latency, clear_cycles), binocular, left_right, Tx FIFO
// depth, the drain's first pop and interval, then {left records, right records, ready cycle}
// per frame.
const std::map<std::string, MatchCase> kCases = {
    {"one_core", {executor_config(1, 2, 1), true, false, 512, 0, 0,
                  {{3, 4, 100}, {2, 5, 110}, {4, 0, 400}}}},
    {"four_cores", {executor_config(4, 3, 2), true, false, 512, 0, 0,
                    {{10, 6, 100}, {5, 3, 120}, {0, 7, 250}, {4, 4, 260}}}},
    {"full_fifo", {executor_config(2, 2, 1), true, false, 2, 200, 2, {{4, 3, 100}, {2, 2, 150}}}},
    {"monocular", {executor_config(3, 2, 1), false, false, 512, 0, 0, {{5, 0, 100}, {7, 0, 110}}}},
    {"left_right", {executor_config(2, 2, 1), true, true, 512, 0, 0, {{3, 5, 100}, {2, 1, 120}}}},
};
// clang-format on

enum class Model { Default, Cycle };

std::uint64_t now_cycle() {
    return sc_core::sc_time_stamp().value() / kPlPs;
}

void wait_until_cycle(std::uint64_t cycle) {
    const sc_core::sc_time time = sc_core::sc_time::from_value(cycle * kPlPs);
    if (time > sc_core::sc_time_stamp()) sc_core::wait(time - sc_core::sc_time_stamp());
}

Feature key_point() {
    Feature record;
    record.x = 100;
    record.y = 50;
    record.descriptor.hi = 0x0123456789ABCDEFull;
    record.descriptor.lo = 0xFEDCBA9876543210ull;
    return record;
}

// The feature extractor's side of the multi buffer: at each frame's cycle, the left (and right)
// section filled with its records and closed.
struct RecordWriter : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<RecordWriter> fe2mb{"fe2mb"};
    MultiBuffer& multi_buffer;
    const MatchCase& match_case;
    std::vector<std::uint64_t> closed;  // cycle at which each frame's sections were closed

    RecordWriter(sc_core::sc_module_name name, MultiBuffer& buffer, const MatchCase& case_to_run)
        : sc_module(name), multi_buffer(buffer), match_case(case_to_run) {
        SC_HAS_PROCESS(RecordWriter);
        SC_THREAD(run);
    }
    void write_image(int frame, int camera, int records) {
        const int section = multi_buffer.acquire(frame, camera);
        std::uint32_t offered = 0;
        const Feature record = key_point();
        for (int i = 0; i < records; ++i)
            write_record(fe2mb, multi_buffer, section, offered, record, kSectionRecords);
        close_section(fe2mb, multi_buffer, section, offered);
    }
    void run() {
        for (std::size_t frame = 0; frame < match_case.frames.size(); ++frame) {
            const FrameInput& input = match_case.frames[frame];
            wait_until_cycle(input.ready);
            write_image(static_cast<int>(frame), 0, input.left);
            if (match_case.binocular) write_image(static_cast<int>(frame), 1, input.right);
            closed.push_back(now_cycle());
        }
    }
};

struct Popped {
    std::uint64_t cycle;
    TxWord word;
};

// The DMA's side of the Tx FIFO: from `drain_from` on, a word every `drain_interval` cycles
// (waiting for one when the FIFO is empty).
struct Drain : sc_core::sc_module {
    TxFifo& fifo;
    const MatchCase& match_case;
    std::vector<Popped> popped;

    Drain(sc_core::sc_module_name name, TxFifo& fifo_to_drain, const MatchCase& case_to_run)
        : sc_module(name), fifo(fifo_to_drain), match_case(case_to_run) {
        SC_HAS_PROCESS(Drain);
        SC_THREAD(run);
    }
    void run() {
        wait_until_cycle(match_case.drain_from);
        while (true) {
            const TxWord word = fifo.pop();
            popped.push_back({now_cycle(), word});
            if (match_case.drain_interval > 0)
                sc_core::wait(sc_core::sc_time::from_value(match_case.drain_interval * kPlPs));
        }
    }
};

// The processor's side of the register file: reads CORES, and programs LEFT_RIGHT if asked.
struct RegisterMaster : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<RegisterMaster> regs{"regs"};
    bool left_right;
    std::uint32_t cores = 0;
    std::uint64_t cores_read_cycle = 0;

    RegisterMaster(sc_core::sc_module_name name, bool check_left_right)
        : sc_module(name), left_right(check_left_right) {
        SC_HAS_PROCESS(RegisterMaster);
        SC_THREAD(run);
    }
    void run() {
        sc_core::wait(
            transact(regs, tlm::TLM_READ_COMMAND, 0xC, reinterpret_cast<std::uint8_t*>(&cores), 4));
        cores_read_cycle = now_cycle();
        if (left_right) {
            std::uint32_t one = 1;
            sc_core::wait(transact(regs, tlm::TLM_WRITE_COMMAND, 0x14,
                                   reinterpret_cast<std::uint8_t*>(&one), 4));
        }
    }
};

struct Bench : sc_core::sc_module {
    Clock pl{kPlMhz};
    Stats stats;
    Tracer tracer;
    MultiBuffer multi_buffer;
    TxFifo tx_fifo;
    std::unique_ptr<ClockTick> clock;
    std::unique_ptr<MatchExecutor> executor;
    std::unique_ptr<MatchExecutorCycle> twin;
    RecordWriter writer;
    Drain drain;
    RegisterMaster processor;

    Bench(sc_core::sc_module_name name, const MatchCase& match_case, Model model)
        : sc_module(name),
          multi_buffer("multi_buffer", kSectionRecords, match_case.binocular, stats, tracer,
                       [](ImageFeatures&&) {}),
          tx_fifo("tx_fifo", match_case.fifo_depth, stats, tracer),
          writer("writer", multi_buffer, match_case),
          drain("drain", tx_fifo, match_case),
          processor("processor", match_case.left_right) {
        writer.fe2mb.bind(multi_buffer.fe2mb);
        if (model == Model::Default) {
            executor = std::make_unique<MatchExecutor>(
                "match_executor", match_case.config, match_case.binocular, kPaperCoordinateBits,
                kRegisterAccessCycles, pl, multi_buffer, tx_fifo, stats, tracer);
            executor->mb2me.bind(multi_buffer.mb2me);
            processor.regs.bind(executor->regs);
        } else {
            clock = std::make_unique<ClockTick>("pl_clock", pl.period());
            twin = std::make_unique<MatchExecutorCycle>(
                "match_executor", match_case.config, match_case.binocular, kPaperCoordinateBits,
                kRegisterAccessCycles, 0, pl, *clock, multi_buffer, tx_fifo, stats, tracer);
            twin->mb2me.bind(multi_buffer.mb2me);
            processor.regs.bind(twin->regs);
        }
    }
};

std::map<std::string, std::unique_ptr<Bench>> g_benches;  // by "<case>_default" and "<case>_cycle"

std::string bench_name(const std::string& name, Model model) {
    return name + (model == Model::Default ? "_default" : "_cycle");
}

// What a frame must show: its span on the match executor [start, end) in PL cycles, the results
// it wrote into the Tx FIFO, and its FSM iterations.
struct FrameExpect {
    std::uint64_t start, end;
    int results;
    std::uint64_t iterations;
};

struct Expect {
    std::vector<FrameExpect> frames;
    std::uint64_t stall_cycles = 0;  // TRANSPORT blocked on the full Tx FIFO
};

std::uint64_t frame_value(const Stats& stats, int frame, const std::string& name) {
    for (const auto& [value, id] : stats.value_names()) {
        const auto& values = stats.frames()[static_cast<std::size_t>(frame)].values;
        if (value == name && static_cast<std::size_t>(id) < values.size())
            return values[static_cast<std::size_t>(id)];
    }
    return Stats::kNoValue;
}

std::uint64_t stall_ps(const Stats& stats) {
    const auto block = stats.stalls().find("match_executor");
    if (block == stats.stalls().end()) return 0;
    const auto queue = block->second.find("tx_fifo");
    return queue == block->second.end() ? 0 : queue->second;
}

void expect_case(const std::string& name, const Expect& expect) {
    const MatchCase& match_case = kCases.at(name);
    for (const Model model : {Model::Default, Model::Cycle}) {
        const std::string name_of_bench = bench_name(name, model);
        SCOPED_TRACE(name_of_bench);
        const Bench& bench = *g_benches.at(name_of_bench);
        // The stub wrote every frame at its cycle (no section was missing).
        std::vector<std::uint64_t> ready;
        for (const FrameInput& input : match_case.frames) ready.push_back(input.ready);
        EXPECT_EQ(ready, bench.writer.closed);
        ASSERT_EQ(expect.frames.size(), bench.stats.frames().size());
        std::uint64_t work_cycles = 0;
        for (std::size_t k = 0; k < expect.frames.size(); ++k) {
            SCOPED_TRACE("frame " + std::to_string(k));
            const FrameExpect& expected = expect.frames[k];
            const Stats::Span* span =
                bench.stats.stage_span(bench.stats.frames()[k], "match_executor");
            ASSERT_NE(nullptr, span);
            EXPECT_EQ(expected.start * kPlPs, span->start_ps);
            EXPECT_EQ(expected.end * kPlPs, span->end_ps);
            work_cycles += expected.end - expected.start;
            int results = 0, ends = 0;
            for (const Popped& popped : bench.drain.popped) {
                if (popped.word.frame != static_cast<int>(k)) continue;
                if (popped.word.eof) {
                    ++ends;
                } else {
                    ++results;
                }
            }
            EXPECT_EQ(expected.results, results);
            EXPECT_EQ(1, ends);
            EXPECT_EQ(expected.iterations,
                      frame_value(bench.stats, static_cast<int>(k), "match_iterations"));
        }
        EXPECT_EQ(expect.stall_cycles * kPlPs, stall_ps(bench.stats));
        // Busy: LOAD ... CLEAR of every iteration, the stalls apart.
        EXPECT_EQ((work_cycles - expect.stall_cycles) * kPlPs,
                  bench.stats.activities().at("match_executor").total_ps());
        // CORES reads the synthesis parameter, at the end of its access.
        EXPECT_EQ(static_cast<std::uint32_t>(match_case.config.cores), bench.processor.cores);
        EXPECT_EQ(static_cast<std::uint64_t>(kRegisterAccessCycles),
                  bench.processor.cores_read_cycle);
    }
}

TEST(MatchExecutorFsm, OneCore) {
    // N = 1, core_latency 2, clear 1; each iteration takes one query.
    expect_case("one_core",
                {{// Frame 0 (ready at 100; no previous left: the trace cores are off): 3
                  // iterations of LOAD 1 + RUNNING |RR| 4 + 2 + TRANSPORT 1 (stereo) + CLEAR 1
                  // = 9: 27 cycles, [100, 127); 3 stereo results.
                  {100, 127, 3, 3},
                  // Frame 1 (ready at 110, starts when frame 0 is done, 127): 2 iterations of
                  // 1 + (max(|RR| 5, |RP| 3) + 2) + 2 (trace, stereo) + 1 = 11: [127, 149);
                  // 2 trace + 2 stereo results.
                  {127, 149, 4, 2},
                  // Frame 2 (ready at 400, the executor idle): 4 iterations of
                  // 1 + (max(0, 2) + 2) + 2 + 1 = 8: [400, 432); 4 trace results (no right
                  // point: the stereo cores have no candidate, but their TRANSPORT cycle stays).
                  {400, 432, 4, 4}}});
}

TEST(MatchExecutorFsm, FourCores) {
    // N = 4, core_latency 3, clear 2.
    expect_case("four_cores",
                {{// Frame 0: g = 4, 4, 2: LOAD 10 + RUNNING 3 x (6 + 3) = 27 + TRANSPORT 10
                  // (stereo only) + CLEAR 3 x 2 = 6: 53 cycles, [100, 153).
                  {100, 153, 10, 3},
                  // Frame 1 (ready at 120, starts at 153): g = 4, 1: LOAD 5 + RUNNING
                  // 2 x (max(3, 10) + 3) = 26 + TRANSPORT 2 x 5 = 10 + CLEAR 2 x 2 = 4: 45,
                  // [153, 198); 5 trace + 5 stereo results.
                  {153, 198, 10, 2},
                  // Frame 2: no left record, no query: 0 cycles at its ready cycle, 250.
                  {250, 250, 0, 0},
                  // Frame 3: RP is frame 2's (empty) left section, so the trace cores are on:
                  // g = 4: LOAD 4 + RUNNING max(4, 0) + 3 = 7 + TRANSPORT 2 x 4 = 8 + CLEAR 2:
                  // 21, [260, 281); 4 stereo results (the trace cores had no candidate).
                  {260, 281, 4, 1}}});
}

TEST(MatchExecutorFsm, AFullTxFifoStallsTransport) {
    // N = 2, core_latency 2, clear 1; a Tx FIFO of 2 words that the stub DMA drains from cycle
    // 200 on, one word every 2 cycles.
    expect_case("full_fifo",
                {{// Frame 0 unstalled: 2 x (LOAD 2 + RUNNING 3 + 2 + TRANSPORT 2 + CLEAR 1) =
                  // 20 cycles, its results due at 107, 108 (iteration 1) and 117, 118 (iteration
                  // 2). 107 and 108 fill the FIFO; the result due at 117 waits for the first pop
                  // (200) and is written at 200; the next, due at 201, finds the FIFO full again
                  // and is written with the pop of 202; CLEAR 203; the end-of-frame word goes in
                  // at 204, with the pop of 204. Stall (200 - 117) + (202 - 201) = 84 cycles:
                  // [100, 204) = 20 + 84.
                  {100, 204, 4, 2},
                  // Frame 1 (ready at 150, starts at 204): LOAD 2 + RUNNING max(2, 4) + 2 +
                  // TRANSPORT 4 + CLEAR 1 = 13, [204, 217). Its results are due at 212..215; the
                  // drain pops 204, 206, 208 (frame 0's end), waits for 212, then 214, 216: the
                  // FIFO holds at most 2 words when a result is due, and the end-of-frame word
                  // of 217 finds one free place: no stall.
                  {204, 217, 4, 1}},
                 84});
    for (const Model model : {Model::Default, Model::Cycle}) {
        const Bench& bench = *g_benches.at(bench_name("full_fifo", model));
        SCOPED_TRACE(bench.basename());
        std::vector<std::uint64_t> pops;
        for (const Popped& popped : bench.drain.popped) pops.push_back(popped.cycle);
        // Frame 0's four results and its end, then frame 1's four (the first popped as soon as
        // it is written, 212) and its end.
        EXPECT_EQ((std::vector<std::uint64_t>{200, 202, 204, 206, 208, 212, 214, 216, 218, 220}),
                  pops);
    }
}

TEST(MatchExecutorFsm, MonocularMatchesOnlyTheTrace) {
    // N = 3, core_latency 2, clear 1; no right image: the stereo cores are off.
    expect_case("monocular",
                {{// Frame 0: no previous left and no right image, no query: 0 cycles at 100.
                  {100, 100, 0, 0},
                  // Frame 1 (ready at 110): g = 3, 3, 1: LOAD 7 + RUNNING 3 x (5 + 2) = 21 +
                  // TRANSPORT 7 (trace only) + CLEAR 3: 38 cycles, [110, 148).
                  {110, 148, 7, 3}}});
}

TEST(MatchExecutorFsm, LeftRightCheckRunsAReversePassFirst) {
    // N = 2, core_latency 2, clear 1; LEFT_RIGHT = 1 (written at cycle 16, before frame 0).
    expect_case("left_right",
                {{// Frame 0: the reverse pass over the 5 right points, g = 2, 2, 1: LOAD 5 +
                  // RUNNING 3 x (|RL| 3 + 2) = 15 + TRANSPORT 5 + CLEAR 3 = 28; then the forward
                  // pass over the 3 left points, g = 2, 1: LOAD 3 + RUNNING 2 x (5 + 2) = 14 +
                  // TRANSPORT 3 + CLEAR 2 = 22. 50 cycles, [100, 150). Every right point's
                  // best left point is the first, 0: only query 0's stereo result passes.
                  {100, 150, 1, 5},
                  // Frame 1 (ready at 120, starts at 150): reverse, 1 right point: 1 + (2 + 2) +
                  // 1 + 1 = 7; forward, g = 2: 2 + (max(1, 3) + 2) + 4 + 1 = 12. 19 cycles,
                  // [150, 169); 2 trace results and query 0's stereo one.
                  {150, 169, 3, 2}}});
}

TEST(MatchExecutorFsm, TransportWritesTraceThenStereoPerCore) {
    // one_core frame 1: each query's trace result, then its stereo result (kind bit 63: 1, 0).
    for (const Model model : {Model::Default, Model::Cycle}) {
        const Bench& bench = *g_benches.at(bench_name("one_core", model));
        SCOPED_TRACE(bench.basename());
        std::vector<Match> frame1;
        for (const Popped& popped : bench.drain.popped)
            if (popped.word.frame == 1 && !popped.word.eof)
                frame1.push_back(unpack_result(popped.word.word, 1, kPaperCoordinateBits));
        ASSERT_EQ(4u, frame1.size());
        const MatchKind kinds[] = {MatchKind::Trace, MatchKind::Stereo, MatchKind::Trace,
                                   MatchKind::Stereo};
        for (std::size_t i = 0; i < 4; ++i) {
            EXPECT_EQ(kinds[i], frame1[i].kind) << i;
            EXPECT_EQ(100, frame1[i].x0);
            EXPECT_EQ(50, frame1[i].y1);
            EXPECT_EQ(0, frame1[i].distance);
        }
    }
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    for (const auto& [name, match_case] : kCases) {
        for (const Model model : {Model::Default, Model::Cycle}) {
            const std::string bench = bench_name(name, model);
            g_benches[bench] = std::make_unique<Bench>(bench.c_str(), match_case, model);
        }
    }
    // Every case is over by cycle 500; the twins' clocks tick until the end.
    sc_core::sc_start(sc_core::sc_time::from_value(1000 * kPlPs));
    return RUN_ALL_TESTS();
}
