// The DMA (docs/timing.md, "DMA"; models/dma/dma.hpp): it takes one Tx FIFO word per
// ceil(8 / beat bytes) cycles into a buffer of two bursts (a burst is the AxiPort's beat bytes x
// max beats) and posts each burst as it fills, without waiting for its response; at the
// end-of-frame word it posts the partial burst, waits for the last response, queues a
// descriptor (at most 4) and raises irq; each frame starts on a burst boundary of the ring
// (dma.ring_bytes); a burst that would overwrite results the processor has not acknowledged
// waits for the ACK; a burst across a 4 KB boundary is split there. Registers: STATUS, FRAME,
// COUNT, ADDR, ACK, each access taking arm.reg_access_cycles (8) and acting at its end.
//
// Each bench is one Dma with a stub producer pushing a frame's words into its Tx FIFO at a given
// cycle, a stub AXI memory on dma2ddr that takes a burst at once and answers a fixed number of
// cycles later, and a stub processor on the registers that, once irq is high, reads STATUS and,
// while a descriptor waits, FRAME, COUNT and ADDR, then writes ACK (after a given delay). The
// checks run after sc_start.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/address_map.hpp"
#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "dma/dma.hpp"
#include "dma/dma_config.hpp"
#include "tx_fifo/tx_fifo.hpp"

namespace binofeat::model {
namespace {

constexpr double kPlMhz = 100;
constexpr std::uint64_t kPlPs = 10000;  // one PL cycle
constexpr int kRegisterAccessCycles = 8;
constexpr std::uint64_t kBase = AddressMap::kResultBase;

std::uint64_t now_cycle() {
    return sc_core::sc_time_stamp().value() / kPlPs;
}

sc_core::sc_time cycles(std::uint64_t n) {
    return sc_core::sc_time::from_value(n * kPlPs);
}

void wait_until_cycle(std::uint64_t cycle) {
    if (cycles(cycle) > sc_core::sc_time_stamp())
        sc_core::wait(cycles(cycle) - sc_core::sc_time_stamp());
}

// Result word i of frame f (any 64-bit pattern will do; its bytes land big-endian).
std::uint64_t result_word(int frame, int i) {
    return 0xA500000000000000ull | static_cast<std::uint64_t>(frame) << 32 |
           static_cast<std::uint64_t>(i);
}

struct FrameInput {
    int words;
    std::uint64_t cycle;  // when the producer pushes them, then the end-of-frame word
};

struct DmaCase {
    AxiPort port;
    int ring_bytes;
    std::uint64_t response_cycles;  // the memory's, from taking a burst
    std::uint64_t processor_from;   // the stub processor does nothing before this cycle
    std::uint64_t ack_delay;        // cycles from reading ADDR to writing ACK
    std::vector<FrameInput> frames;
};

struct Producer : sc_core::sc_module {
    TxFifo& fifo;
    const DmaCase& dma_case;
    Producer(sc_core::sc_module_name name, TxFifo& fifo_to_fill, const DmaCase& case_to_run)
        : sc_module(name), fifo(fifo_to_fill), dma_case(case_to_run) {
        SC_HAS_PROCESS(Producer);
        SC_THREAD(run);
    }
    void run() {
        for (std::size_t index = 0; index < dma_case.frames.size(); ++index) {
            wait_until_cycle(dma_case.frames[index].cycle);
            const int frame = static_cast<int>(index);
            for (int i = 0; i < dma_case.frames[index].words; ++i)
                fifo.push({result_word(frame, i), frame, false});
            fifo.push({0, frame, true});
        }
    }
};

struct Burst {
    std::uint64_t cycle, address, bytes;
    unsigned beats, beat_bytes, id;
    bool operator==(const Burst& other) const {
        return cycle == other.cycle && address == other.address && bytes == other.bytes &&
               beats == other.beats && beat_bytes == other.beat_bytes && id == other.id;
    }
};
std::ostream& operator<<(std::ostream& os, const Burst& burst) {
    return os << "{cycle " << burst.cycle << ", 0x" << std::hex << burst.address << std::dec << ", "
              << burst.bytes << " B, " << burst.beats << " x " << burst.beat_bytes << " B, id "
              << burst.id << "}";
}

// An AXI memory that takes a write at once and answers `response_cycles` later.
struct Memory : sc_core::sc_module {
    tlm_utils::simple_target_socket<Memory> dma2ddr{"dma2ddr"};
    std::uint64_t response_cycles;
    std::vector<Burst> bursts;
    std::map<std::uint64_t, std::uint8_t> bytes;

    Memory(sc_core::sc_module_name name, std::uint64_t response)
        : sc_module(name), response_cycles(response) {
        dma2ddr.register_b_transport(this, &Memory::b_transport);
    }
    void b_transport(tlm::tlm_generic_payload& payload, sc_core::sc_time& delay) {
        const AxiAttributes* attributes = payload.get_extension<AxiAttributes>();
        bursts.push_back({(sc_core::sc_time_stamp() + delay).value() / kPlPs, payload.get_address(),
                          payload.get_data_length(), attributes ? attributes->beats : 0,
                          attributes ? attributes->beat_bytes : 0,
                          attributes ? attributes->id : 0});
        for (unsigned i = 0; i < payload.get_data_length(); ++i)
            bytes[payload.get_address() + i] = payload.get_data_ptr()[i];
        delay += cycles(response_cycles);
        payload.set_response_status(tlm::TLM_OK_RESPONSE);
    }
    std::uint64_t word_at(std::uint64_t address) const {
        std::uint64_t word = 0;
        for (int byte = 0; byte < 8; ++byte)
            word = word << 8 | bytes.at(address + static_cast<std::uint64_t>(byte));
        return word;
    }
};

// One descriptor as the processor saw it: the cycle it began (its STATUS read), the registers,
// and the cycle its ACK took effect.
struct Round {
    std::uint64_t start;
    std::uint32_t frame, count, address;
    std::uint64_t acked;
    bool operator==(const Round& other) const {
        return start == other.start && frame == other.frame && count == other.count &&
               address == other.address && acked == other.acked;
    }
};
std::ostream& operator<<(std::ostream& os, const Round& round) {
    return os << "{start " << round.start << ", frame " << round.frame << ", count " << round.count
              << ", 0x" << std::hex << round.address << std::dec << ", acked " << round.acked
              << "}";
}

struct Processor : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<Processor> regs{"regs"};
    sc_core::sc_in<bool> irq{"irq"};
    const DmaCase& dma_case;
    std::vector<Round> rounds;

    Processor(sc_core::sc_module_name name, const DmaCase& case_to_run)
        : sc_module(name), dma_case(case_to_run) {
        SC_HAS_PROCESS(Processor);
        SC_THREAD(run);
    }
    std::uint32_t access(std::uint32_t offset, bool write, std::uint32_t value = 0) {
        sc_core::wait(transact(regs, write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND, offset,
                               reinterpret_cast<std::uint8_t*>(&value), 4));
        return value;
    }
    void run() {
        while (true) {
            if (!irq.read()) sc_core::wait(irq.posedge_event());
            wait_until_cycle(dma_case.processor_from);
            while (true) {
                Round round{};
                round.start = now_cycle();
                if ((access(0x00, false) & 1) == 0) break;
                round.frame = access(0x04, false);
                round.count = access(0x08, false);
                round.address = access(0x0C, false);
                sc_core::wait(cycles(dma_case.ack_delay));
                access(0x10, true, 1);
                round.acked = now_cycle();
                rounds.push_back(round);
            }
        }
    }
};

struct IrqEdge {
    std::uint64_t cycle;
    bool level;
    bool operator==(const IrqEdge& other) const {
        return cycle == other.cycle && level == other.level;
    }
};
std::ostream& operator<<(std::ostream& os, const IrqEdge& edge) {
    return os << "{" << edge.cycle << ", " << edge.level << "}";
}

struct IrqMonitor : sc_core::sc_module {
    sc_core::sc_in<bool> irq{"irq"};
    std::vector<IrqEdge> edges;
    explicit IrqMonitor(sc_core::sc_module_name name) : sc_module(name) {
        SC_HAS_PROCESS(IrqMonitor);
        SC_METHOD(changed);
        sensitive << irq;
        dont_initialize();
    }
    void changed() { edges.push_back({now_cycle(), irq.read()}); }
};

DmaConfig ring(int bytes) {
    DmaConfig config;
    config.ring_bytes = bytes;
    return config;
}

struct Bench : sc_core::sc_module {
    Clock pl{kPlMhz};
    Stats stats;
    Tracer tracer;
    TxFifo tx_fifo;
    Dma dma;
    Producer producer;
    Memory memory;
    Processor processor;
    IrqMonitor monitor;
    // The DMA sets it; a register write (the processor's thread) clears it, as in the SoC.
    sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS> irq{"irq"};

    Bench(sc_core::sc_module_name name, const DmaCase& dma_case)
        : sc_module(name),
          tx_fifo("tx_fifo", 1024, stats, tracer),
          dma("dma", ring(dma_case.ring_bytes), kRegisterAccessCycles, dma_case.port, pl, tx_fifo,
              stats, tracer),
          producer("producer", tx_fifo, dma_case),
          memory("memory", dma_case.response_cycles),
          processor("processor", dma_case),
          monitor("monitor") {
        dma.dma2ddr.bind(memory.dma2ddr);
        processor.regs.bind(dma.regs);
        dma.irq.bind(irq);
        processor.irq.bind(irq);
        monitor.irq.bind(irq);
    }
    std::uint64_t stall_cycles(const std::string& queue) const {
        const auto block = stats.stalls().find("dma");
        if (block == stats.stalls().end()) return 0;
        const auto it = block->second.find(queue);
        return it == block->second.end() ? 0 : it->second / kPlPs;
    }
    // The frame's span on the DMA, [first word taken, descriptor queued], in cycles.
    std::pair<std::uint64_t, std::uint64_t> span(int frame) const {
        const Stats::Span* span =
            stats.stage_span(stats.frames().at(static_cast<std::size_t>(frame)), "dma");
        if (span == nullptr) return {~0ull, ~0ull};
        EXPECT_EQ(0u, span->start_ps % kPlPs);
        EXPECT_EQ(0u, span->end_ps % kPlPs);
        return {span->start_ps / kPlPs, span->end_ps / kPlPs};
    }
};

using Span = std::pair<std::uint64_t, std::uint64_t>;

// HP-port shapes: AxiPort{beat bytes, max beats, outstanding}.
const std::map<std::string, DmaCase> kCases = {
    // 128-byte bursts into a ring of 3 bursts (384 bytes); the memory answers 20 cycles after a
    // burst; the processor acknowledges 100 cycles after reading ADDR.
    {"ring", {{8, 16, 8}, 384, 20, 0, 100, {{20, 10}, {24, 60}, {3, 400}, {0, 500}}}},
    // 4-byte beats, 8 per burst (32 bytes), one burst in flight; the memory answers after 30.
    {"narrow", {{4, 8, 1}, 1 << 20, 30, 0, 0, {{16, 10}}}},
    // Five one-word frames at once; the processor looks only from cycle 300 on.
    {"queue", {{8, 16, 8}, 1 << 20, 20, 300, 0, {{1, 10}, {1, 10}, {1, 10}, {1, 10}, {1, 10}}}},
    // 96-byte bursts (12 beats of 8 bytes): frame 1 starts at ring offset 4032 and its first
    // burst crosses the 4 KB boundary.
    {"four_kb", {{8, 12, 8}, 4800, 20, 0, 0, {{504, 0}, {12, 600}}}},
};

std::map<std::string, std::unique_ptr<Bench>> g_benches;

constexpr unsigned kDmaId = axi_id::dma * 16;  // AxID of the DMA's only engine

TEST(DmaRing, BurstsWrapAroundTheRingAndWaitForTheAck) {
    const Bench& bench = *g_benches.at("ring");
    // Frame 0, 20 words taken one per cycle from 10: words 0-15 fill a burst, posted at 26
    // (after word 15's cycle, 25); words 16-19 and the end (30) post the partial 32 bytes.
    // Responses at 46 and 50: the descriptor and irq at 50. The next frame starts at ring
    // offset 160 rounded up to a burst, 256.
    // Frame 1, 24 words from 60: a full burst at offset 256 posted at 76 (256 + 128 = 384 does
    // not reach frame 0's results, offset 0 + ring 384); the partial 64 bytes at the end (84)
    // go to offset 384 = ring offset 0, over frame 0: they wait for frame 0's ACK, at 190, and
    // answer at 210. Frame 2, 3 words from 400, at offset 448 -> 512 = ring offset 128: posted
    // at the end, 403, answered at 423. Frame 3 has no word: no burst.
    EXPECT_EQ((std::vector<Burst>{{26, kBase, 128, 16, 8, kDmaId},
                                  {30, kBase + 128, 32, 4, 8, kDmaId},
                                  {76, kBase + 256, 128, 16, 8, kDmaId},
                                  {190, kBase, 64, 8, 8, kDmaId},
                                  {403, kBase + 128, 24, 3, 8, kDmaId}}),
              bench.memory.bursts);
    EXPECT_EQ(190u - 84u, bench.stall_cycles("result_ring"));
    // The results as the processor finds them: frame 1's first 16 words from ring offset 256,
    // its last 8 from offset 0; frame 2's 3 from offset 128; each word big-endian.
    for (int i = 0; i < 24; ++i) {
        const std::uint64_t at = i < 16 ? 256 + 8 * i : 8 * (i - 16);
        EXPECT_EQ(result_word(1, i), bench.memory.word_at(kBase + at)) << i;
    }
    for (int i = 0; i < 3; ++i)
        EXPECT_EQ(result_word(2, i), bench.memory.word_at(kBase + 128 + 8 * i));
    // Frame 0's word 19 (offset 152) was not overwritten by frame 2's three words (128-151).
    EXPECT_EQ(result_word(0, 19), bench.memory.word_at(kBase + 152));
}

TEST(DmaRing, DescriptorsInterruptAndAck) {
    const Bench& bench = *g_benches.at("ring");
    // irq rises with each descriptor (50, 210, 423); the processor reads STATUS, FRAME, COUNT and
    // ADDR (4 x 8 cycles), waits 100 and writes ACK, which acts 8 cycles later: 50 + 32 + 100 + 8
    // = 190. Frame 3's descriptor (at 500, no bursts to wait for) is queued while frame 2's is
    // unacknowledged: irq stays high, and the processor's next round, at frame 2's ACK (563),
    // finds it. Its ADDR: frame 2 ended at offset 512 + 24 -> 640 = ring offset 256.
    EXPECT_EQ((std::vector<Round>{{50, 0, 20, kBase, 190},
                                  {210, 1, 24, kBase + 256, 350},
                                  {423, 2, 3, kBase + 128, 563},
                                  {563, 3, 0, kBase + 256, 703}}),
              bench.processor.rounds);
    EXPECT_EQ((std::vector<IrqEdge>{
                  {50, true}, {190, false}, {210, true}, {350, false}, {423, true}, {703, false}}),
              bench.monitor.edges);
    // Each frame from its first word to its descriptor.
    EXPECT_EQ(Span(10, 50), bench.span(0));
    EXPECT_EQ(Span(60, 210), bench.span(1));
    EXPECT_EQ(Span(400, 423), bench.span(2));
    EXPECT_EQ(Span(500, 500), bench.span(3));
}

TEST(DmaPort, NarrowBurstsAndTwoBurstBuffers) {
    const Bench& bench = *g_benches.at("narrow");
    // 4-byte beats: a word takes ceil(8 / 4) = 2 cycles, word i at 10 + 2i; a burst is 8 beats,
    // 32 bytes, 4 words: B0 (words 0-3) posted at 18, B1 at 26, B2 at 34, B3 at 42. One burst in
    // flight: B0 goes at 18 (answer 48), B1 at 48 (78), B2 at 78 (108), B3 at 108 (138). B3,
    // ready at 42, finds both buffers taken (B1 being written, B2 waiting) and waits until B1
    // goes at 48: a stall of 6 cycles; the end-of-frame word is taken at 48, the descriptor
    // and irq come with B3's response, 138.
    EXPECT_EQ((std::vector<Burst>{{18, kBase, 32, 8, 4, kDmaId},
                                  {48, kBase + 32, 32, 8, 4, kDmaId},
                                  {78, kBase + 64, 32, 8, 4, kDmaId},
                                  {108, kBase + 96, 32, 8, 4, kDmaId}}),
              bench.memory.bursts);
    EXPECT_EQ(6u, bench.stall_cycles("burst_buffers"));
    EXPECT_EQ(Span(10, 138), bench.span(0));
    EXPECT_EQ((std::vector<Round>{{138, 0, 16, kBase, 178}}), bench.processor.rounds);
    // Busy: the 16 words (10-42) and the wait for the last response (108-138).
    EXPECT_EQ((32u + 30u) * kPlPs, bench.stats.activities().at("dma").total_ps());
    for (int i = 0; i < 16; ++i) EXPECT_EQ(result_word(0, i), bench.memory.word_at(kBase + 8 * i));
}

TEST(DmaQueue, AFifthDescriptorWaitsForAnAck) {
    const Bench& bench = *g_benches.at("queue");
    // Frame f: its word at c, its end at c + 1 posts 8 bytes, answered 20 later, when the
    // descriptor is queued and frame f + 1's word is taken: c = 10, 31, 52, 73, 94. Each frame
    // at the next burst boundary, 128 f. Frame 4's response (115) finds 4 descriptors queued:
    // it waits for the first ACK, which the processor (from 300: STATUS, FRAME, COUNT, ADDR,
    // ACK, 5 x 8 cycles per descriptor) writes at 340.
    EXPECT_EQ((std::vector<Burst>{{11, kBase, 8, 1, 8, kDmaId},
                                  {32, kBase + 128, 8, 1, 8, kDmaId},
                                  {53, kBase + 256, 8, 1, 8, kDmaId},
                                  {74, kBase + 384, 8, 1, 8, kDmaId},
                                  {95, kBase + 512, 8, 1, 8, kDmaId}}),
              bench.memory.bursts);
    EXPECT_EQ(Span(10, 31), bench.span(0));
    EXPECT_EQ(Span(31, 52), bench.span(1));
    EXPECT_EQ(Span(52, 73), bench.span(2));
    EXPECT_EQ(Span(73, 94), bench.span(3));
    EXPECT_EQ(Span(94, 340), bench.span(4));
    EXPECT_EQ(340u - 115u, bench.stall_cycles("descriptor_queue"));
    std::vector<Round> rounds;
    for (std::uint32_t frame = 0; frame < 5; ++frame)
        rounds.push_back({300 + 40 * frame, frame, 1,
                          static_cast<std::uint32_t>(kBase + 128 * frame), 340 + 40 * frame});
    EXPECT_EQ(rounds, bench.processor.rounds);
    // irq from the first descriptor until the last ACK.
    EXPECT_EQ((std::vector<IrqEdge>{{31, true}, {500, false}}), bench.monitor.edges);
}

TEST(DmaPort, ABurstAcrossA4KbBoundaryIsSplit) {
    const Bench& bench = *g_benches.at("four_kb");
    // 96-byte bursts (12 beats): frame 0's 504 words (taken at 0..503) are 42 full bursts, burst
    // k posted at 12 (k + 1) to offset 96 k; the last answers at 504 + 20 = 524. Frame 1 starts
    // at 4032 (a burst boundary); its 12 words (600..611) make one burst at 612, split at 4096
    // into 64 bytes (8 beats) and 32 bytes (4 beats), both answered at 632.
    std::vector<Burst> expected;
    for (std::uint64_t burst = 0; burst < 42; ++burst)
        expected.push_back({12 * (burst + 1), kBase + 96 * burst, 96, 12, 8, kDmaId});
    expected.push_back({612, kBase + 4032, 64, 8, 8, kDmaId});
    expected.push_back({612, kBase + 4096, 32, 4, 8, kDmaId});
    EXPECT_EQ(expected, bench.memory.bursts);
    EXPECT_EQ(Span(0, 524), bench.span(0));
    EXPECT_EQ(Span(600, 632), bench.span(1));
    EXPECT_EQ((std::vector<Round>{{524, 0, 504, kBase, 564}, {632, 1, 12, kBase + 4032, 672}}),
              bench.processor.rounds);
    for (int i = 0; i < 12; ++i)
        EXPECT_EQ(result_word(1, i), bench.memory.word_at(kBase + 4032 + 8 * i)) << i;
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    for (const auto& [name, dma_case] : kCases)
        g_benches[name] = std::make_unique<Bench>(name.c_str(), dma_case);
    sc_core::sc_start();
    return RUN_ALL_TESTS();
}
