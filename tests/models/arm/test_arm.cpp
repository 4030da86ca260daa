// The ARM stub's software costs (docs/timing.md, "ARM"; models/arm/arm.hpp), in processor-clock
// cycles: arm.irq_latency_cycles after the interrupt (from the processor edge at or after it) it
// reads FRAME, COUNT and ADDR (each AXI-Lite access arm.reg_access_cycles PL cycles, acting at
// its end), reads the results in bursts on its DDR port (a frame may wrap the result ring), then
// per packet of up to (payload - 10) / 8 results spends arm.per_packet_cycles +
// arm.per_result_cycles x n processor cycles, from the processor edge at or after the previous
// step, and hands the packet to the MAC (the call returns when the MAC has taken it); at least
// one packet per frame; then it writes ACK. At boot it programs the match executor's checks and
// enables the captures.
//
// One bench: the Arm with a stub DMA on arm2dma (the DMA's register table, raising irq with a
// descriptor at given PL cycles and dropping it at the ACK), a stub memory on arm2ddr holding a
// result ring and answering every burst a fixed 20 PL cycles later, stub register files on
// arm2me / arm2cap_l / arm2cap_r and a stub MAC on arm2eth that holds one packet (a full queue).
// The processor runs at 250 MHz (4,000 ps a cycle, 2.5 per PL cycle of 10,000 ps), so an
// interrupt on an odd PL cycle falls between two processor edges. Times are picoseconds.
#include <gtest/gtest.h>
#include <tlm_utils/simple_target_socket.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <vector>

#include "arm/arm.hpp"
#include "arm/arm_config.hpp"
#include "common/address_map.hpp"
#include "common/axi.hpp"
#include "common/clock.hpp"
#include "common/registers.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "io/results.hpp"

namespace binofeat::model {
namespace {

constexpr double kPlMhz = 100;
constexpr std::uint64_t kPlPs = 10000;  // one PL cycle
constexpr std::uint64_t kCpuPs = 4000;  // one processor cycle at 250 MHz
constexpr int kRegisterAccessCycles = 8;
constexpr std::uint64_t kAccessPs = kRegisterAccessCycles * kPlPs;  // 80,000
constexpr std::uint64_t kMemoryResponseCycles = 20;
constexpr std::uint64_t kBase = AddressMap::kResultBase;
constexpr std::uint64_t kRingBytes = 4096;
constexpr int kPayloadBytes = 50;  // (50 - 10) / 8 = 5 results per packet

std::uint64_t now_ps() {
    return sc_core::sc_time_stamp().value();
}

std::uint64_t ring_word(std::uint64_t i) {
    return 0xC0DE000000000000ull | i;
}

ArmConfig arm_config() {
    ArmConfig config;
    config.clock_mhz = 250;
    config.irq_latency_cycles = 100;
    config.per_packet_cycles = 250;
    config.per_result_cycles = 3;
    config.reg_access_cycles = kRegisterAccessCycles;
    return config;
}

ArmSoftware arm_software() {
    ArmSoftware software;
    software.thresholds.hamming_threshold = 30;
    software.thresholds.parallel_tolerance = 3;
    software.thresholds.max_disparity = 96;
    software.thresholds.ratio_percent = 80;
    software.thresholds.left_right = true;
    software.binocular = true;
    software.result_ring_bytes = kRingBytes;
    software.udp_payload_bytes = kPayloadBytes;
    return software;
}

struct Write {
    std::uint64_t offset;
    std::uint32_t value;
    std::uint64_t effect_ps;
    bool operator==(const Write& other) const {
        return offset == other.offset && value == other.value && effect_ps == other.effect_ps;
    }
};
std::ostream& operator<<(std::ostream& os, const Write& write) {
    return os << "{0x" << std::hex << write.offset << std::dec << " = " << write.value << " at "
              << write.effect_ps << "}";
}

// A block's register file seen from the processor: every write, at the end of its access.
struct RegisterStub : sc_core::sc_module {
    tlm_utils::simple_target_socket<RegisterStub> regs{"regs"};
    std::vector<Write> writes;
    explicit RegisterStub(sc_core::sc_module_name name) : sc_module(name) {
        regs.register_b_transport(this, &RegisterStub::b_transport);
    }
    void b_transport(tlm::tlm_generic_payload& payload, sc_core::sc_time& delay) {
        sc_core::wait(delay + sc_core::sc_time::from_value(kAccessPs));
        delay = sc_core::SC_ZERO_TIME;
        std::uint32_t value = 0;
        std::memcpy(&value, payload.get_data_ptr(), 4);
        if (payload.is_write()) writes.push_back({payload.get_address(), value, now_ps()});
        payload.set_response_status(tlm::TLM_OK_RESPONSE);
    }
};

struct Descriptor {
    std::uint64_t irq_cycle;  // PL cycle
    std::uint32_t frame, count, address;
};

struct RegisterAccess {
    std::uint64_t offset, call_ps;
    bool operator==(const RegisterAccess& other) const {
        return offset == other.offset && call_ps == other.call_ps;
    }
};
std::ostream& operator<<(std::ostream& os, const RegisterAccess& access) {
    return os << "{0x" << std::hex << access.offset << std::dec << " at " << access.call_ps << "}";
}

// The DMA's register side: raises irq with each descriptor at its cycle (once the previous one
// is acknowledged) and drops it at the ACK.
struct DmaStub : sc_core::sc_module {
    tlm_utils::simple_target_socket<DmaStub> regs{"regs"};
    sc_core::sc_out<bool> irq{"irq"};
    RegisterFile file{{{0x00, "STATUS", Access::RO, 0, ""},
                       {0x04, "FRAME", Access::RO, 0, ""},
                       {0x08, "COUNT", Access::RO, 0, ""},
                       {0x0C, "ADDR", Access::RO, 0, ""},
                       {0x10, "ACK", Access::WO, 0, ""}}};
    std::vector<Descriptor> descriptors;
    std::vector<RegisterAccess> accesses;  // every access, at its call
    std::vector<std::uint64_t> acked_ps;   // each ACK's effect
    std::vector<std::uint64_t> irq_ps;     // each rise
    sc_core::sc_event acked;

    DmaStub(sc_core::sc_module_name name, std::vector<Descriptor> to_raise)
        : sc_module(name), descriptors(std::move(to_raise)) {
        regs.register_b_transport(this, &DmaStub::b_transport);
        file.set_access_time(sc_core::sc_time::from_value(kAccessPs));
        file.on_write([this](const std::string& reg, std::uint32_t value) {
            if (reg != "ACK" || (value & 1) == 0) return;
            file.set("STATUS", 0);
            irq.write(false);
            acked_ps.push_back(now_ps());
            acked.notify(sc_core::SC_ZERO_TIME);
        });
        SC_HAS_PROCESS(DmaStub);
        SC_THREAD(run);
    }
    void b_transport(tlm::tlm_generic_payload& payload, sc_core::sc_time& delay) {
        accesses.push_back({payload.get_address(), (sc_core::sc_time_stamp() + delay).value()});
        file.b_transport(payload, delay);
    }
    void run() {
        for (const Descriptor& descriptor : descriptors) {
            const sc_core::sc_time time =
                sc_core::sc_time::from_value(descriptor.irq_cycle * kPlPs);
            if (time > sc_core::sc_time_stamp()) sc_core::wait(time - sc_core::sc_time_stamp());
            file.set("STATUS", 1);
            file.set("FRAME", descriptor.frame);
            file.set("COUNT", descriptor.count);
            file.set("ADDR", descriptor.address);
            irq.write(true);
            irq_ps.push_back(now_ps());
            sc_core::wait(acked);
        }
    }
};

struct Read {
    std::uint64_t call_ps, address, bytes;
    unsigned beats, id;
    bool operator==(const Read& other) const {
        return call_ps == other.call_ps && address == other.address && bytes == other.bytes &&
               beats == other.beats && id == other.id;
    }
};
std::ostream& operator<<(std::ostream& os, const Read& read) {
    return os << "{" << read.call_ps << ", 0x" << std::hex << read.address << std::dec << ", "
              << read.bytes << " B, " << read.beats << " beats, id " << read.id << "}";
}

// The result ring in DDR (word i at offset 8 i, big-endian); each burst answered 20 PL cycles
// after the call.
struct Memory : sc_core::sc_module {
    tlm_utils::simple_target_socket<Memory> arm2ddr{"arm2ddr"};
    std::vector<Read> reads;
    explicit Memory(sc_core::sc_module_name name) : sc_module(name) {
        arm2ddr.register_b_transport(this, &Memory::b_transport);
    }
    void b_transport(tlm::tlm_generic_payload& payload, sc_core::sc_time& delay) {
        const AxiAttributes* attributes = payload.get_extension<AxiAttributes>();
        reads.push_back({(sc_core::sc_time_stamp() + delay).value(), payload.get_address(),
                         payload.get_data_length(), attributes ? attributes->beats : 0,
                         attributes ? attributes->id : 0});
        for (unsigned i = 0; i < payload.get_data_length(); ++i) {
            const std::uint64_t at = payload.get_address() + i - kBase;
            payload.get_data_ptr()[i] =
                static_cast<std::uint8_t>(ring_word(at / 8) >> (8 * (7 - at % 8)));
        }
        delay += sc_core::sc_time::from_value(kMemoryResponseCycles * kPlPs);
        payload.set_response_status(tlm::TLM_OK_RESPONSE);
    }
};

struct Packet {
    std::uint64_t call_ps, return_ps;
    bool parsed;  // a payload of ours (docs/formats.md)
    PayloadView payload;
};

// The MAC: takes each packet at once, except packet `held` (its queue full), which it takes
// only at `held_until_ps`.
struct MacStub : sc_core::sc_module {
    tlm_utils::simple_target_socket<MacStub> arm2eth{"arm2eth"};
    std::size_t held;
    std::uint64_t held_until_ps;
    std::vector<Packet> packets;
    MacStub(sc_core::sc_module_name name, std::size_t held_packet, std::uint64_t until)
        : sc_module(name), held(held_packet), held_until_ps(until) {
        arm2eth.register_b_transport(this, &MacStub::b_transport);
    }
    void b_transport(tlm::tlm_generic_payload& payload, sc_core::sc_time& delay) {
        sc_core::wait(delay);
        delay = sc_core::SC_ZERO_TIME;
        Packet packet{now_ps(), 0, false, {}};
        packet.parsed =
            parse_payload(payload.get_data_ptr(), payload.get_data_length(), packet.payload);
        if (packets.size() == held && now_ps() < held_until_ps)
            sc_core::wait(sc_core::sc_time::from_value(held_until_ps - now_ps()));
        packet.return_ps = now_ps();
        packets.push_back(packet);
        payload.set_response_status(tlm::TLM_OK_RESPONSE);
    }
};

struct Bench : sc_core::sc_module {
    Clock pl{kPlMhz};
    Stats stats;
    Tracer tracer;
    Arm arm;
    DmaStub dma;
    Memory memory;
    RegisterStub match_executor, capture_left, capture_right;
    MacStub mac;
    sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS> irq{"irq"};

    explicit Bench(sc_core::sc_module_name name)
        : sc_module(name),
          arm("arm", arm_config(), arm_software(), AxiPort{8, 16, 8}, pl, stats, tracer),
          // Frame 0: 12 results from the ring's start; frame 1: 7 results from 32 bytes before
          // the ring's end (4 there, 3 from the start); frame 2: none.
          dma("dma", {{100, 0, 12, static_cast<std::uint32_t>(kBase)},
                      {601, 1, 7, static_cast<std::uint32_t>(kBase + kRingBytes - 32)},
                      {1001, 2, 0, static_cast<std::uint32_t>(kBase + 96)}}),
          memory("memory"),
          match_executor("match_executor"),
          capture_left("capture_left"),
          capture_right("capture_right"),
          // Frame 1's first packet (the fourth) finds the MAC's queue full until 8,500,000 ps.
          mac("mac", 3, 8500000) {
        arm.arm2ddr.bind(memory.arm2ddr);
        arm.arm2dma.bind(dma.regs);
        arm.arm2me.bind(match_executor.regs);
        arm.arm2cap_l.bind(capture_left.regs);
        arm.arm2cap_r.bind(capture_right.regs);
        arm.arm2eth.bind(mac.arm2eth);
        arm.irq.bind(irq);
        dma.irq.bind(irq);
    }
};

std::unique_ptr<Bench> g_bench;

TEST(ArmBoot, ProgramsTheChecksThenEnablesTheCaptures) {
    // One 80,000 ps access after the other from 0: the five thresholds, then CTRL = 1 of each
    // capture.
    EXPECT_EQ((std::vector<Write>{{0x0, 30, 80000},
                                  {0x4, 3, 160000},
                                  {0x8, 96, 240000},
                                  {0x10, 80, 320000},
                                  {0x14, 1, 400000}}),
              g_bench->match_executor.writes);
    EXPECT_EQ((std::vector<Write>{{0x0, 1, 480000}}), g_bench->capture_left.writes);
    EXPECT_EQ((std::vector<Write>{{0x0, 1, 560000}}), g_bench->capture_right.writes);
}

TEST(ArmFrames, InterruptLatencyThenTheDescriptorRegisters) {
    const DmaStub& dma = g_bench->dma;
    EXPECT_EQ((std::vector<std::uint64_t>{1000000, 6010000, 10010000}), dma.irq_ps);
    // Frame 0: irq at PL cycle 100 = 1,000,000 ps = processor edge 250; + 100 cycles = edge
    // 350: FRAME at 1,400,000, then COUNT and ADDR 80,000 ps apart.
    // Frame 1: irq at PL cycle 601 = 6,010,000 ps, between edges 1502 and 1503: edge 1503 +
    // 100 = 1603: 6,412,000. Frame 2: irq at 10,010,000, edge 2503 + 100: 10,412,000.
    // ACK: after the last packet (below), acting 80,000 ps after its call.
    std::vector<RegisterAccess> expected;
    for (const std::uint64_t edge : {350, 1603, 2603}) {
        for (std::uint64_t read = 0; read < 3; ++read)
            expected.push_back({0x04 + 4 * read, kCpuPs * edge + kAccessPs * read});
        expected.push_back({0x10, 0});  // the ACK's call, below
    }
    expected[3].call_ps = 4984000;
    expected[7].call_ps = 9524000;
    expected[11].call_ps = 11652000;
    EXPECT_EQ(expected, dma.accesses);
    EXPECT_EQ((std::vector<std::uint64_t>{5064000, 9604000, 11732000}), dma.acked_ps);
}

TEST(ArmFrames, ResultsReadInBurstsAcrossTheRingsEnd) {
    // At the end of ADDR's access: frame 0's 96 bytes, one burst of 12 beats (AxID 4 x 16);
    // frame 1 from 4064: the 32 bytes to the ring's end, then 24 from its start, both at once;
    // frame 2 reads nothing.
    EXPECT_EQ((std::vector<Read>{{1640000, kBase, 96, 12, 64},
                                 {6652000, kBase + 4064, 32, 4, 64},
                                 {6652000, kBase, 24, 3, 64}}),
              g_bench->memory.reads);
}

TEST(ArmFrames, PerPacketAndPerResultCosts) {
    const auto& packets = g_bench->mac.packets;
    ASSERT_EQ(6u, packets.size());
    // Frame 0: the reads answer at 1,640,000 + 200,000 = 1,840,000 = edge 460; 12 results in
    // packets of 5, 5, 2: edge 460 + 250 + 3 x 5 = 725 (2,900,000), 725 + 265 = 990
    // (3,960,000), 990 + 250 + 3 x 2 = 1246 (4,984,000).
    // Frame 1: reads answer at 6,852,000 = edge 1713; 7 results in 5, 2: 1713 + 265 = 1978
    // (7,912,000), which the MAC takes at 8,500,000 = edge 2125; 2125 + 256 = 2381 (9,524,000).
    // Frame 2: ADDR done at 10,652,000 = edge 2663, no read; one empty packet (the last):
    // 2663 + 250 = 2913 (11,652,000).
    struct Expected {
        std::uint64_t call_ps, return_ps;
        int frame, sequence, count;
        bool last;
    };
    const Expected expected[] = {{kCpuPs * 725, kCpuPs * 725, 0, 0, 5, false},
                                 {kCpuPs * 990, kCpuPs * 990, 0, 1, 5, false},
                                 {kCpuPs * 1246, kCpuPs * 1246, 0, 2, 2, true},
                                 {kCpuPs * 1978, 8500000, 1, 0, 5, false},
                                 {kCpuPs * 2381, kCpuPs * 2381, 1, 1, 2, true},
                                 {kCpuPs * 2913, kCpuPs * 2913, 2, 0, 0, true}};
    for (std::size_t i = 0; i < 6; ++i) {
        SCOPED_TRACE("packet " + std::to_string(i));
        EXPECT_TRUE(packets[i].parsed);
        EXPECT_EQ(expected[i].call_ps, packets[i].call_ps);
        EXPECT_EQ(expected[i].return_ps, packets[i].return_ps);
        EXPECT_EQ(expected[i].frame, packets[i].payload.frame);
        EXPECT_EQ(expected[i].sequence, packets[i].payload.sequence);
        EXPECT_EQ(expected[i].count, packets[i].payload.count);
        EXPECT_EQ(expected[i].last, packets[i].payload.last);
    }
}

TEST(ArmFrames, PacketsCarryTheRingsWordsInOrder) {
    const auto& packets = g_bench->mac.packets;
    ASSERT_EQ(6u, packets.size());
    std::vector<std::uint64_t> frame0, frame1;
    for (std::size_t i = 0; i < 3; ++i)
        frame0.insert(frame0.end(), packets[i].payload.words.begin(),
                      packets[i].payload.words.end());
    for (std::size_t i = 3; i < 5; ++i)
        frame1.insert(frame1.end(), packets[i].payload.words.begin(),
                      packets[i].payload.words.end());
    std::vector<std::uint64_t> expected0, expected1;
    for (std::uint64_t i = 0; i < 12; ++i) expected0.push_back(ring_word(i));
    for (const std::uint64_t i : {508, 509, 510, 511, 0, 1, 2}) expected1.push_back(ring_word(i));
    EXPECT_EQ(expected0, frame0);
    EXPECT_EQ(expected1, frame1);
}

TEST(ArmFrames, StagesStallAndBusyTime) {
    const Stats& stats = g_bench->stats;
    ASSERT_EQ(3u, stats.frames().size());
    // Each frame from its first register read to the end of its ACK.
    const std::uint64_t spans[][2] = {{1400000, 5064000}, {6412000, 9604000}, {10412000, 11732000}};
    for (std::size_t frame = 0; frame < 3; ++frame) {
        const Stats::Span* span = stats.stage_span(stats.frames()[frame], "arm");
        ASSERT_NE(nullptr, span);
        EXPECT_EQ(spans[frame][0], span->start_ps) << frame;
        EXPECT_EQ(spans[frame][1], span->end_ps) << frame;
    }
    // The wait for the MAC: 8,500,000 - 7,912,000.
    EXPECT_EQ(588000u, stats.stalls().at("arm").at("ethernet_queue"));
    // Busy: the three spans without that wait: 3,664,000 + (3,192,000 - 588,000) + 1,320,000.
    EXPECT_EQ(7588000u, stats.activities().at("arm").total_ps());
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    g_bench = std::make_unique<Bench>("bench");
    sc_core::sc_start();
    return RUN_ALL_TESTS();
}
