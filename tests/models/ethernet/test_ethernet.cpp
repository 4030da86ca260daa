// The Ethernet MAC stub (docs/timing.md, "Ethernet"; models/ethernet/ethernet.hpp): a frame
// occupies the wire for 8 (preamble) + max(60, frame) + 4 (FCS) bytes at ethernet.rate_mbps,
// 8 x 10^6 / rate ps a byte, then 12 bytes of inter-frame gap; the queue of
// ethernet.queue_packets includes the packet on the wire, which leaves it when its last byte
// has been sent; a packet offered to a full queue is taken (the call returns) when one leaves.
// A frame is the UDP payload (10 + 8 n bytes for n results, docs/formats.md) in UDP, IPv4 and
// Ethernet II headers, 42 bytes more.
//
// Two benches, each a MAC with a stub processor on arm2eth that hands it payloads at given
// times; the MAC's on_sent callback records when each frame starts on the wire. Times are
// picoseconds; the checks run after sc_start.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "common/axi.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "ethernet/ethernet.hpp"
#include "ethernet/ethernet_config.hpp"
#include "io/results.hpp"

namespace binofeat::model {
namespace {

std::uint64_t now_ps() {
    return sc_core::sc_time_stamp().value();
}

struct Offer {
    std::uint64_t at_ps;  // when the processor hands it over
    int frame, sequence, results;
    bool last;
};

struct Handed {
    std::uint64_t call_ps, return_ps;
    std::vector<std::uint8_t> payload;
};

struct Sender : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<Sender> arm2eth{"arm2eth"};
    std::vector<Offer> offers;
    std::vector<Handed> handed;

    Sender(sc_core::sc_module_name name, std::vector<Offer> to_offer)
        : sc_module(name), offers(std::move(to_offer)) {
        SC_HAS_PROCESS(Sender);
        SC_THREAD(run);
    }
    void run() {
        for (const Offer& offer : offers) {
            if (offer.at_ps > now_ps())
                sc_core::wait(sc_core::sc_time::from_value(offer.at_ps - now_ps()));
            std::vector<std::uint64_t> words;
            for (int i = 0; i < offer.results; ++i) words.push_back(0x5EED000000000000ull | i);
            std::vector<std::uint8_t> payload =
                make_payload(offer.frame, offer.sequence, offer.last, words.data(), words.size(),
                             kPaperCoordinateBits);
            const std::uint64_t call = now_ps();
            sc_core::wait(transact(arm2eth, tlm::TLM_WRITE_COMMAND, 0, payload.data(),
                                   static_cast<unsigned>(payload.size())));
            handed.push_back({call, now_ps(), payload});
        }
    }
};

EthernetConfig mac_config(double rate_mbps, int queue_packets) {
    EthernetConfig config;
    config.rate_mbps = rate_mbps;
    config.queue_packets = queue_packets;
    return config;
}

struct Bench : sc_core::sc_module {
    Stats stats;
    Tracer tracer;
    EthernetMac ethernet;
    Sender sender;
    std::vector<PcapRecord> sent;

    Bench(sc_core::sc_module_name name, const EthernetConfig& config, std::vector<Offer> offers)
        : sc_module(name),
          ethernet("ethernet", config, stats, tracer),
          sender("sender", std::move(offers)) {
        sender.arm2eth.bind(ethernet.arm2eth);
        ethernet.on_sent = [this](PcapRecord&& record) { sent.push_back(std::move(record)); };
    }
    const Stats::Span* span(int frame) const {
        return stats.stage_span(stats.frames().at(static_cast<std::size_t>(frame)), "ethernet");
    }
};

// 1000 Mb/s: 8,000 ps a byte; a queue of 2. Four frames of 182, 0, 5 and 1 results, the first
// three handed over at once at 0, the fourth at 20,000,000.
std::unique_ptr<Bench> g_gigabit;
// 100 Mb/s: 80,000 ps a byte; a queue of 1. Two packets of one frame (3 results, then 2, the
// last), both handed over at 0.
std::unique_ptr<Bench> g_fast;
// 300 Mb/s, where a byte is not a whole number of picoseconds (26,666.67): two frames of 182 and
// 0 results handed over at 0.
std::unique_ptr<Bench> g_odd_rate;

TEST(EthernetWire, FrameTimeIncludesPreambleMinimumFrameAndFcs) {
    const Bench& bench = *g_gigabit;
    ASSERT_EQ(4u, bench.sent.size());
    // Frames: 42 + 10 + 8 n bytes: 1508 (n = 182), 52 (n = 0, padded to 60 on the wire), 92
    // (n = 5), 60 (n = 1). On the wire 8 + max(60, frame) + 4: 1520 bytes (12,160,000 ps), 72
    // (576,000), 104 (832,000), 72 (576,000); a gap of 12 bytes (96,000) after each.
    // Frame 0 from 0 to 12,160,000; frame 1 after the gap, 12,256,000 to 12,832,000; frame 2
    // 12,928,000 to 13,760,000; frame 3 when it comes, the line idle, 20,000,000 to 20,576,000.
    const std::uint64_t starts[] = {0, 12256000, 12928000, 20000000};
    const std::uint64_t ends[] = {12160000, 12832000, 13760000, 20576000};
    const std::size_t sizes[] = {1508, 52, 92, 60};
    for (int frame = 0; frame < 4; ++frame) {
        SCOPED_TRACE("frame " + std::to_string(frame));
        EXPECT_EQ(starts[frame], bench.sent[frame].time_ps);
        EXPECT_EQ(sizes[frame], bench.sent[frame].frame.size());
        const Stats::Span* span = bench.span(frame);
        ASSERT_NE(nullptr, span);
        EXPECT_EQ(starts[frame], span->start_ps);
        EXPECT_EQ(ends[frame], span->end_ps);
        // Each is its frame's last packet: the frame is done at its last byte.
        EXPECT_TRUE(bench.stats.frames()[frame].done);
        EXPECT_EQ(ends[frame], bench.stats.frames()[frame].done_ps);
        // The frame carries the payload the processor handed over.
        std::vector<std::uint8_t> payload;
        ASSERT_TRUE(udp_payload(bench.sent[frame].frame, payload));
        EXPECT_EQ(bench.sender.handed[frame].payload, payload);
    }
    // Busy: the frames on the wire, not the gaps.
    EXPECT_EQ(12160000u + 576000u + 832000u + 576000u,
              bench.stats.activities().at("ethernet").total_ps());
}

TEST(EthernetQueue, TheQueueIncludesThePacketOnTheWire) {
    const Bench& bench = *g_gigabit;
    ASSERT_EQ(4u, bench.sender.handed.size());
    // Two places: frames 0 and 1 are taken at 0; frame 2 waits until frame 0's last byte has
    // left, 12,160,000; frame 3 finds room at once.
    const std::uint64_t returns[] = {0, 0, 12160000, 20000000};
    for (int frame = 0; frame < 4; ++frame)
        EXPECT_EQ(returns[frame], bench.sender.handed[frame].return_ps) << frame;
    const Stats::Buffer& queue = bench.stats.buffers().at("ethernet.queue");
    EXPECT_EQ(2u, queue.capacity);
    EXPECT_EQ(2u, queue.max);
}

TEST(EthernetQueue, OnePlaceAndTwoPacketsOfOneFrame) {
    const Bench& bench = *g_fast;
    ASSERT_EQ(2u, bench.sent.size());
    ASSERT_EQ(2u, bench.sender.handed.size());
    // Frames 42 + 10 + 24 = 76 and 42 + 10 + 16 = 68 bytes; on the wire 88 (7,040,000 ps) and
    // 80 (6,400,000); gap 12 x 80,000 = 960,000. The second packet is taken when the first has
    // left (7,040,000), goes on the wire after the gap (8,000,000) and ends at 14,400,000.
    EXPECT_EQ(0u, bench.sent[0].time_ps);
    EXPECT_EQ(76u, bench.sent[0].frame.size());
    EXPECT_EQ(8000000u, bench.sent[1].time_ps);
    EXPECT_EQ(68u, bench.sent[1].frame.size());
    EXPECT_EQ(0u, bench.sender.handed[0].return_ps);
    EXPECT_EQ(7040000u, bench.sender.handed[1].return_ps);
    // The frame's stage spans both packets; it is done at the last packet's last byte.
    const Stats::Span* span = bench.span(0);
    ASSERT_NE(nullptr, span);
    EXPECT_EQ(0u, span->start_ps);
    EXPECT_EQ(14400000u, span->end_ps);
    EXPECT_TRUE(bench.stats.frames()[0].done);
    EXPECT_EQ(14400000u, bench.stats.frames()[0].done_ps);
    EXPECT_EQ(7040000u + 6400000u, bench.stats.activities().at("ethernet").total_ps());
}

TEST(EthernetWire, ARateWhoseByteIsNotAWholePicosecond) {
    const Bench& bench = *g_odd_rate;
    ASSERT_EQ(2u, bench.sent.size());
    // 1520 bytes x 8 / 300 Mb/s = 40,533,333.3 ps (40,533,333 at the kernel's 1 ps); the gap, 96
    // bits, 320,000 ps; the second frame, 72 bytes, 1,920,000 ps from 40,853,333.
    const Stats::Span* first = bench.span(0);
    const Stats::Span* second = bench.span(1);
    ASSERT_NE(nullptr, first);
    ASSERT_NE(nullptr, second);
    EXPECT_EQ(40533333u, first->end_ps);
    EXPECT_EQ(40853333u, second->start_ps);
    EXPECT_EQ(42773333u, second->end_ps);
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    g_gigabit = std::make_unique<Bench>("gigabit", mac_config(1000, 2),
                                        std::vector<Offer>{{0, 0, 0, 182, true},
                                                           {0, 1, 0, 0, true},
                                                           {0, 2, 0, 5, true},
                                                           {20000000, 3, 0, 1, true}});
    g_fast = std::make_unique<Bench>("fast", mac_config(100, 1),
                                     std::vector<Offer>{{0, 0, 0, 3, false}, {0, 0, 1, 2, true}});
    g_odd_rate =
        std::make_unique<Bench>("odd_rate", mac_config(300, 2),
                                std::vector<Offer>{{0, 0, 0, 182, true}, {0, 1, 0, 0, true}});
    sc_core::sc_start();
    return RUN_ALL_TESTS();
}
