// The Tx FIFO (models/tx_fifo/tx_fifo.hpp): `tx_fifo.depth` words; a push into a full FIFO
// waits until the consumer has taken a word (the match executor's TRANSPORT stall), try_push
// refuses instead (the twin), a pop from an empty FIFO waits for a word (the DMA); the level is
// the words inside, traced and reported as a buffer. Two benches, each a stub producer and a
// stub consumer acting at given PL cycles on a FIFO of its own; the checks run after sc_start.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "tx_fifo/tx_fifo.hpp"

namespace binofeat::model {
namespace {

constexpr std::uint64_t kPlPs = 10000;  // one PL cycle at 100 MHz

std::uint64_t now_cycle() {
    return sc_core::sc_time_stamp().value() / kPlPs;
}

void wait_until_cycle(std::uint64_t cycle) {
    const sc_core::sc_time time = sc_core::sc_time::from_value(cycle * kPlPs);
    if (time > sc_core::sc_time_stamp()) sc_core::wait(time - sc_core::sc_time_stamp());
}

// What a stub saw: the cycle an access returned, the word, and the level right after it.
struct Access {
    std::uint64_t cycle;
    TxWord word;
    std::uint64_t level;
    bool accepted = true;  // try_push's answer
};

// Depth 3: the producer pushes five words at cycle 0 (blocking); the consumer pops one at
// cycles 10, 20, 30, 40, 50.
struct BlockingBench : sc_core::sc_module {
    Stats stats;
    Tracer tracer;
    TxFifo fifo{"tx_fifo", 3, stats, tracer};
    std::vector<Access> pushes, pops;

    explicit BlockingBench(sc_core::sc_module_name name) : sc_module(name) {
        SC_HAS_PROCESS(BlockingBench);
        SC_THREAD(produce);
        SC_THREAD(consume);
    }
    void produce() {
        for (int i = 0; i < 5; ++i) {
            const TxWord word{0x100u + static_cast<std::uint64_t>(i), 0, false};
            fifo.push(word);
            pushes.push_back({now_cycle(), word, fifo.level()});
        }
    }
    void consume() {
        for (std::uint64_t cycle = 10; cycle <= 50; cycle += 10) {
            wait_until_cycle(cycle);
            const TxWord word = fifo.pop();
            pops.push_back({now_cycle(), word, fifo.level()});
        }
    }
};

// Depth 2: the producer tries three words at cycle 0, waits for the consumer's first pop and
// tries the third again, then pushes an end-of-frame marker at cycle 12. The consumer pops at 5,
// 6 and 7, and at 8 waits on the empty FIFO.
struct NonBlockingBench : sc_core::sc_module {
    Stats stats;
    Tracer tracer;
    TxFifo fifo{"tx_fifo", 2, stats, tracer};
    std::vector<Access> pushes, pops;

    explicit NonBlockingBench(sc_core::sc_module_name name) : sc_module(name) {
        SC_HAS_PROCESS(NonBlockingBench);
        SC_THREAD(produce);
        SC_THREAD(consume);
    }
    void try_one(const TxWord& word) {
        const bool accepted = fifo.try_push(word);
        pushes.push_back({now_cycle(), word, fifo.level(), accepted});
    }
    void produce() {
        for (int i = 0; i < 3; ++i) try_one({0x200u + static_cast<std::uint64_t>(i), 0, false});
        sc_core::wait(fifo.data_read_event());
        try_one({0x203, 0, false});
        wait_until_cycle(12);
        const TxWord end{0, 7, true};
        fifo.push(end);
        pushes.push_back({now_cycle(), end, fifo.level()});
    }
    void consume() {
        for (std::uint64_t cycle = 5; cycle <= 8; ++cycle) {
            wait_until_cycle(cycle);
            const TxWord word = fifo.pop();
            pops.push_back({now_cycle(), word, fifo.level()});
        }
    }
};

std::unique_ptr<BlockingBench> g_blocking;
std::unique_ptr<NonBlockingBench> g_non_blocking;

TEST(TxFifo, APushIntoAFullFifoWaitsForAPop) {
    const auto& pushes = g_blocking->pushes;
    ASSERT_EQ(5u, pushes.size());
    // Three words fit at cycle 0; the fourth goes in with the pop of cycle 10, the fifth with
    // the pop of 20; the FIFO is full (3) after each.
    const std::uint64_t cycles[] = {0, 0, 0, 10, 20}, levels[] = {1, 2, 3, 3, 3};
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(cycles[i], pushes[i].cycle) << i;
        EXPECT_EQ(levels[i], pushes[i].level) << i;
    }
}

TEST(TxFifo, PopsComeInOrderAndLowerTheLevel) {
    const auto& pops = g_blocking->pops;
    ASSERT_EQ(5u, pops.size());
    // Each pop takes the oldest word: 3 -> 2 at 10 and 20 (refilled at once by the waiting
    // push), then 2, 1, 0 at 30, 40, 50.
    const std::uint64_t levels[] = {2, 2, 2, 1, 0};
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(10 * (i + 1), pops[i].cycle) << i;
        EXPECT_EQ(0x100u + i, pops[i].word.word) << i;
        EXPECT_EQ(levels[i], pops[i].level) << i;
    }
}

TEST(TxFifo, TheLevelIsReportedAsABuffer) {
    const Stats::Buffer& buffer = g_blocking->stats.buffers().at("tx_fifo");
    EXPECT_EQ(3u, buffer.capacity);
    EXPECT_EQ(3u, buffer.max);
    EXPECT_EQ(0u, buffer.last);
    EXPECT_EQ(50 * kPlPs, buffer.last_ps);
    // Level x time: 3 from 0 to 30 (the dips of 10 and 20 last no time), 2 from 30 to 40, 1 from
    // 40 to 50: 3 x 300,000 + 2 x 100,000 + 1 x 100,000 = 1,200,000 level-picoseconds.
    EXPECT_EQ(1200000.0L, buffer.weighted);
}

TEST(TxFifo, TryPushRefusesAFullFifo) {
    const auto& pushes = g_non_blocking->pushes;
    ASSERT_EQ(5u, pushes.size());
    // At 0: two words in, the third refused (level stays 2).
    EXPECT_TRUE(pushes[0].accepted);
    EXPECT_TRUE(pushes[1].accepted);
    EXPECT_FALSE(pushes[2].accepted);
    EXPECT_EQ(2u, pushes[2].level);
    EXPECT_EQ(0u, pushes[2].cycle);
    // Woken by the pop of cycle 5, the retry goes in at 5: 1 -> 2.
    EXPECT_TRUE(pushes[3].accepted);
    EXPECT_EQ(5u, pushes[3].cycle);
    EXPECT_EQ(2u, pushes[3].level);
    // The end-of-frame marker at 12, into an empty FIFO.
    EXPECT_EQ(12u, pushes[4].cycle);
}

TEST(TxFifo, APopFromAnEmptyFifoWaitsForAWord) {
    const auto& pops = g_non_blocking->pops;
    ASSERT_EQ(4u, pops.size());
    // 5, 6, 7: the words accepted, in order (the refused 0x202 was never stored).
    EXPECT_EQ(5u, pops[0].cycle);
    EXPECT_EQ(0x200u, pops[0].word.word);
    EXPECT_EQ(1u, pops[0].level);
    EXPECT_EQ(6u, pops[1].cycle);
    EXPECT_EQ(0x201u, pops[1].word.word);
    EXPECT_EQ(1u, pops[1].level);
    EXPECT_EQ(7u, pops[2].cycle);
    EXPECT_EQ(0x203u, pops[2].word.word);
    EXPECT_EQ(0u, pops[2].level);
    // The pop of 8 returns at 12 with the marker, its frame and its TLAST intact.
    EXPECT_EQ(12u, pops[3].cycle);
    EXPECT_TRUE(pops[3].word.eof);
    EXPECT_EQ(7, pops[3].word.frame);
    EXPECT_EQ(0u, pops[3].level);
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    g_blocking = std::make_unique<BlockingBench>("blocking");
    g_non_blocking = std::make_unique<NonBlockingBench>("non_blocking");
    sc_core::sc_start();
    return RUN_ALL_TESTS();
}
