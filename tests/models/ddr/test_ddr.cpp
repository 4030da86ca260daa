// The two DDR timing models through their target socket, on a small bench: a stub AXI master
// with two ports (S_AXI_HP0, S_AXI_HP1) on a memory of its own, made by make_ddr() from
// `ddr.model`, and a script per port run from time 0. Exact times against cycle counts
// computed by hand below: the ideal server (occupancy ceil(bytes / ddr.bytes_per_cycle), then
// ddr.latency_cycles; back-to-back bursts queue; same-cycle requests go by port priority) and
// the DDR3 path (a burst's data crosses its HP port at one beat per cycle; the response comes
// after the device's timing, configs/ddr3/zc706_ddr3_1066_x32.cfg, plus ddr.latency_cycles),
// then the AXI3 rules and byte enables. All benches run in one elaboration; the checks run after
// sc_start as GoogleTest cases over what the run recorded.
//
// The hand computations use the ZC706 part: tCK = 1.875 ns, CL 7, CWL 6, tRCD 7, tCCD 4, BL8 on
// a 32-bit bus (32 B, 4 tCK of data per column burst), a 4 KB page per bank (bank = address
// bits 12-14); the PL clock is 100 MHz (10 ns a cycle), ddr.beat_bytes 8 (a 128-byte burst is
// 16 beats), ddr.latency_cycles 30. A DRAM time becomes a PL cycle at the first PL edge at or
// after it; a PL time becomes a DRAM tick at the first tick at or after it.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "common/axi.hpp"
#include "ddr/ddr.hpp"
#include "ddr/ddr3_memory.hpp"
#include "ddr/ideal_ddr.hpp"
#include "raw_transaction.hpp"

namespace binofeat::model {
namespace {

constexpr std::uint64_t kPl = 10000;  // ps per PL cycle at 100 MHz

std::map<std::string, std::uint64_t> g_value;  // what the run measured, by bench.what
std::map<std::string, tlm::tlm_response_status> g_status;
std::map<std::string, nlohmann::ordered_json> g_figures;  // each bench's ddr figures at the end

struct Bench;
using Script = std::function<void(Bench&)>;

// A stub AXI master on two ports of its own memory; script 0 drives S_AXI_HP0, script 1
// S_AXI_HP1 (either may be empty), each from time 0 in its own thread.
struct Bench : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<Bench> hp0{"hp0"}, hp1{"hp1"};
    Clock pl{100};
    Stats stats;
    Tracer tracer;
    std::unique_ptr<Ddr> ddr;
    Script scripts[2];
    const AxiMaster master{0, 8, 16, 8};

    Bench(sc_core::sc_module_name n, const DdrConfig& cfg, Script on_hp0, Script on_hp1 = {})
        : sc_module(n), scripts{std::move(on_hp0), std::move(on_hp1)} {
        AddressMap map;
        map.frame_bytes = 64 * 1024;
        ddr = make_ddr("ddr", pl, cfg, map, stats, tracer);
        ddr->add_port("S_AXI_HP0", "bench");
        hp0.bind(ddr->axi);
        ddr->add_port("S_AXI_HP1", "bench");
        hp1.bind(ddr->axi);
        SC_HAS_PROCESS(Bench);
        SC_THREAD(run_hp0);
        SC_THREAD(run_hp1);
    }
    void run_hp0() {
        if (scripts[0]) scripts[0](*this);
    }
    void run_hp1() {
        if (scripts[1]) scripts[1](*this);
    }

    std::string key(const std::string& what) const { return std::string(basename()) + "." + what; }
    static std::uint64_t cycle() { return sc_core::sc_time_stamp().value() / kPl; }
    static std::uint64_t cycle_after(const sc_core::sc_time& delay) {
        return (sc_core::sc_time_stamp() + delay).value() / kPl;
    }
    static void wait_until(std::uint64_t c) {
        const sc_core::sc_time t = sc_core::sc_time::from_value(c * kPl);
        if (t > sc_core::sc_time_stamp()) sc_core::wait(t - sc_core::sc_time_stamp());
    }
    // A burst with the master's AXI attributes; records the cycles its data phase ends and its
    // response comes under `what` (what.data_end, what.response) and returns the phases.
    Phases burst(tlm_utils::simple_initiator_socket<Bench>& port, tlm::tlm_command cmd,
                 std::uint64_t address, unsigned bytes, const std::string& what) {
        static std::uint8_t data[256];
        const Phases ph = transact_phases(port, cmd, address, data, bytes, &master);
        g_value[key(what + ".data_end")] = cycle_after(ph.data_end);
        g_value[key(what + ".response")] = cycle_after(ph.response);
        return ph;
    }
    // Busy cycles of one of the memory's activities so far (a port channel, or the memory).
    std::uint64_t busy(const std::string& activity) const {
        return stats.activities().at(activity).total_ps() / kPl;
    }
    tlm::tlm_response_status raw(tlm::tlm_command cmd, std::uint64_t address, std::uint8_t* data,
                                 unsigned length, const test::RawOptions& o = {}) {
        return test::raw_transaction(hp0, cmd, address, data, length, o);
    }
};

DdrConfig ideal(double bytes_per_cycle) {
    DdrConfig c;
    c.model = "ideal";
    c.bytes_per_cycle = bytes_per_cycle;
    return c;
}

// --- ideal ---

void one_server(Bench& b) {
    b.burst(b.hp0, tlm::TLM_READ_COMMAND, 0, 128, "read");
    // The ideal model checks no AXI3 rule: a burst across a 4 KB boundary goes through.
    AxiAttributes a;
    a.beat_bytes = 8;
    a.beats = 16;
    std::uint8_t buf[128] = {};
    g_status[b.key("crosses_4k")] = b.raw(tlm::TLM_READ_COMMAND, 0xFC0, buf, 128, {&a});
}

void back_to_back(Bench& b) {
    // Three bursts issued in cycle 0 without waiting: each returns at once with its delays.
    for (const char* what : {"first", "second", "third"})
        b.burst(b.hp0, tlm::TLM_READ_COMMAND, 0, 128, what);
    // Later, with the server idle: the burst starts at its arrival.
    Bench::wait_until(100);
    b.burst(b.hp0, tlm::TLM_READ_COMMAND, 0, 8, "idle");
}

void high_priority_second(Bench& b) {
    sc_core::wait(sc_core::SC_ZERO_TIME);  // a delta after HP1's request
    b.burst(b.hp0, tlm::TLM_READ_COMMAND, 0, 128, "hp0");
}

void low_priority_first(Bench& b) {
    b.burst(b.hp1, tlm::TLM_READ_COMMAND, 0x1000, 128, "hp1");
}

// --- ddr3 ---

void miss_then_write(Bench& b) {
    // A 128-byte read through HP0 at cycle 0 and, after its response, a 128-byte write through
    // HP1 to another bank (docs/ddr.md has the arithmetic).
    sc_core::wait(b.burst(b.hp0, tlm::TLM_READ_COMMAND, 0, 128, "read").response);
    g_value[b.key("read_channel_busy")] = b.busy("ddr.S_AXI_HP0.read");
    g_value[b.key("write_issue")] = Bench::cycle();
    const Phases ph = b.burst(b.hp1, tlm::TLM_WRITE_COMMAND, 0x1000, 128, "write");
    g_value[b.key("write_returns")] = Bench::cycle();
    sc_core::wait(ph.response);
    g_value[b.key("write_channel_busy")] = b.busy("ddr.S_AXI_HP1.write");
}

void miss_then_hit(Bench& b) {
    sc_core::wait(b.burst(b.hp0, tlm::TLM_READ_COMMAND, 0, 128, "miss").response);
    g_value[b.key("hit_issue")] = Bench::cycle();
    sc_core::wait(b.burst(b.hp0, tlm::TLM_READ_COMMAND, 128, 128, "hit").response);
    g_value[b.key("read_channel_busy")] = b.busy("ddr.S_AXI_HP0.read");
}

void two_reads_in_flight(Bench& b) {
    b.burst(b.hp0, tlm::TLM_READ_COMMAND, 0, 128, "first");
    b.burst(b.hp0, tlm::TLM_READ_COMMAND, 128, 128, "second");
}

void axi3_rules(Bench& b) {
    std::uint8_t buf[256] = {};
    AxiAttributes a;
    a.beat_bytes = 8;
    a.beats = 16;
    g_status[b.key("crosses_4k")] = b.raw(tlm::TLM_READ_COMMAND, 0xFC0, buf, 128, {&a});
    a.beats = 17;
    g_status[b.key("17_beats")] = b.raw(tlm::TLM_READ_COMMAND, 0x0, buf, 136, {&a});
    a.beats = 16;
    a.beat_bytes = 16;
    g_status[b.key("wider_than_port")] = b.raw(tlm::TLM_READ_COMMAND, 0x0, buf, 128, {&a});
    a.beat_bytes = 8;
    a.burst = AxiAttributes::Burst::Wrap;
    g_status[b.key("wrap")] = b.raw(tlm::TLM_READ_COMMAND, 0x0, buf, 128, {&a});
    g_status[b.key("no_attributes")] = b.raw(tlm::TLM_READ_COMMAND, 0xFC0, buf, 128);
    g_status[b.key("streaming_width")] =
        b.raw(tlm::TLM_WRITE_COMMAND, 0x0, buf, 128, {nullptr, nullptr, 0, 8});
    g_status[b.key("ignore")] = b.raw(tlm::TLM_IGNORE_COMMAND, 0x0, buf, 128);
    g_status[b.key("outside")] = b.raw(tlm::TLM_READ_COMMAND, 0x0FFFFFF0, buf, 32);
    // burst_run splits at the boundary, so the same buffer goes through.
    burst_run(b.hp0, b.master, tlm::TLM_READ_COMMAND, 0xFC0, buf, 128);
    g_value[b.key("split_ok")] = 1;
}

void byte_enables(Bench& b) {
    // Only the enabled bytes of a write change memory.
    std::uint8_t ones[8];
    std::memset(ones, 0x11, 8);
    unsigned char be[2] = {TLM_BYTE_ENABLED, TLM_BYTE_DISABLED};
    std::uint8_t zero[8] = {};
    b.raw(tlm::TLM_WRITE_COMMAND, 0x2000, zero, 8);
    g_status[b.key("write")] = b.raw(tlm::TLM_WRITE_COMMAND, 0x2000, ones, 8, {nullptr, be, 2});
    std::uint8_t back[8] = {};
    b.raw(tlm::TLM_READ_COMMAND, 0x2000, back, 8);
    std::uint64_t pattern = 0;
    for (int i = 0; i < 8; ++i) pattern = pattern << 8 | back[i];
    g_value[b.key("pattern")] = pattern;
}

std::uint64_t value(const std::string& key) {
    const auto it = g_value.find(key);
    return it == g_value.end() ? ~std::uint64_t{0} : it->second;
}

TEST(Factory, DdrModelChoosesTheClass) {
    EXPECT_EQ("ideal", g_figures.at("ideal_one_server")["model"]);
    EXPECT_EQ("ddr3", g_figures.at("ddr3_miss_then_write")["model"]);
    EXPECT_EQ(1u, value("factory.ideal_is_ideal"));
    EXPECT_EQ(1u, value("factory.ddr3_is_ddr3"));
    EXPECT_EQ(1u, value("factory.unknown_throws"));
}

TEST(IdealDdr, OccupancyThenLatency) {
    // 128 B at 16 B/cycle: ceil(128 / 16) = 8 cycles of occupancy, then 30 of latency = 38.
    EXPECT_EQ(8u, value("ideal_one_server.read.data_end"));
    EXPECT_EQ(38u, value("ideal_one_server.read.response"));
    // No AXI3 check in the ideal model.
    EXPECT_EQ(tlm::TLM_OK_RESPONSE, g_status["ideal_one_server.crosses_4k"]);
    // No port channels, no device: no per-port figures.
    EXPECT_FALSE(g_figures.at("ideal_one_server").contains("ports"));
    EXPECT_EQ(16.0, g_figures.at("ideal_one_server")["bytes_per_cycle"]);
}

TEST(IdealDdr, BackToBackBurstsQueue) {
    // 128 B at 12 B/cycle: ceil(10.67) = 11 cycles each. Issued together in cycle 0, they
    // occupy the server over [0, 11), [11, 22), [22, 33); each responds 30 cycles after its
    // occupancy: 41, 52, 63.
    EXPECT_EQ(11u, value("ideal_queue.first.data_end"));
    EXPECT_EQ(41u, value("ideal_queue.first.response"));
    EXPECT_EQ(22u, value("ideal_queue.second.data_end"));
    EXPECT_EQ(52u, value("ideal_queue.second.response"));
    EXPECT_EQ(33u, value("ideal_queue.third.data_end"));
    EXPECT_EQ(63u, value("ideal_queue.third.response"));
    // 8 B at cycle 100, the server free since 33: ceil(8 / 12) = 1 cycle, [100, 101), then 30.
    EXPECT_EQ(101u, value("ideal_queue.idle.data_end"));
    EXPECT_EQ(131u, value("ideal_queue.idle.response"));
    // Busy 11 x 3 + 1 = 34 cycles.
    EXPECT_EQ(34u, g_figures.at("ideal_queue")["busy_cycles"]);
}

TEST(IdealDdr, SameCycleRequestsGoByPortPriority) {
    // HP1 asks a delta before HP0, in the same cycle: both are in one round, and HP0 (port 0)
    // goes first: HP0 [0, 11) and 41, HP1 [11, 22) and 52.
    EXPECT_EQ(41u, value("ideal_priority.hp0.response"));
    EXPECT_EQ(22u, value("ideal_priority.hp1.data_end"));
    EXPECT_EQ(52u, value("ideal_priority.hp1.response"));
}

TEST(Ddr3Memory, ReadThroughAnHpPortToAnIdleDevice) {
    // Row miss (bank 0 closed): ACT at tick 0, RD at tRCD = 7, 11, 15, 19 (tCCD); data
    // 7 + CL = 14 .. 19 + 7 + 4 = 30 tCK = 26.25 .. 56.25 ns: the first beat reaches the port at
    // PL edge 3. The port's read channel carries the 16 beats one per cycle, cycles 3 .. 19 (the
    // DRAM's data ends at edge 6, before); the response 30 cycles later. For a read AxiTiming's
    // data phase ends with the response.
    EXPECT_EQ(49u, value("ddr3_miss_then_write.read.response"));
    EXPECT_EQ(49u, value("ddr3_miss_then_write.read.data_end"));
    EXPECT_EQ(16u, value("ddr3_miss_then_write.read_channel_busy"));
}

TEST(Ddr3Memory, WriteCrossesItsPortFirst) {
    // Issued at 49: 16 beats on HP1's write channel, one per cycle, 49 .. 65; the call returns
    // at 65 (the data phase ends there). The controller takes it at 650 ns = tick 346.7, 347;
    // bank 1 (0x1000) is closed: ACT 347, WR 354 (and 358, 362, 366), data until 366 + CWL 6 +
    // 4 = 376 tCK = 705 ns, edge 71; + 30 = 101.
    EXPECT_EQ(49u, value("ddr3_miss_then_write.write_issue"));
    EXPECT_EQ(65u, value("ddr3_miss_then_write.write_returns"));
    EXPECT_EQ(65u, value("ddr3_miss_then_write.write.data_end"));
    EXPECT_EQ(101u, value("ddr3_miss_then_write.write.response"));
    EXPECT_EQ(16u, value("ddr3_miss_then_write.write_channel_busy"));
}

TEST(Ddr3Memory, RowMissThenRowHit) {
    // The miss as above: response 49. The next 128 B of the same row at 49 = 490 ns: tick
    // ceil(261.3) = 262; row 0 is open, a hit: RD 262, 266, 270, 274 (no ACT, no tRCD); data
    // 269 .. 274 + 7 + 4 = 285 tCK = 504.4 .. 534.4 ns: edges 51 and 54. The read channel
    // carries the 16 beats 51 .. 67; + 30 = 97: 48 cycles after the issue, one less than the
    // miss (tRCD is 13.1 ns, and the PL edges round).
    EXPECT_EQ(49u, value("ddr3_hit.miss.response"));
    EXPECT_EQ(49u, value("ddr3_hit.hit_issue"));
    EXPECT_EQ(97u, value("ddr3_hit.hit.response"));
    EXPECT_EQ(32u, value("ddr3_hit.read_channel_busy"));
    // 8 column bursts: the first opens the row (a miss), the other 7 hit it.
    const auto& device = g_figures.at("ddr3_hit")["device"];
    EXPECT_EQ(1u, device["row_misses"]);
    EXPECT_EQ(7u, device["row_hits"]);
    EXPECT_EQ(0u, device["row_conflicts"]);
    const auto& hp0 = g_figures.at("ddr3_hit")["ports"]["S_AXI_HP0"];
    EXPECT_EQ("bench", hp0["master"]);
    EXPECT_EQ(2u, hp0["transactions"]);
    EXPECT_EQ(256u, hp0["bytes_read"]);
    EXPECT_EQ(48u, hp0["latency_cycles"]["p50"]);
    EXPECT_EQ(49u, hp0["latency_cycles"]["max"]);
}

TEST(Ddr3Memory, TwoReadsInFlightShareTheReadChannel) {
    // Both issued in cycle 0. The first as above (data 14 .. 30 tCK, channel 3 .. 19, 49). The
    // second hits the open row: RD at max(last command + 1 = 20, RD + tCCD = 23) = 23, 27, 31,
    // 35; data 30 .. 46 tCK = 56.25 .. 86.25 ns (edges 6 and 9), right behind the first on the
    // DRAM bus. Its beats wait for the read channel: 19 .. 35; + 30 = 65.
    EXPECT_EQ(49u, value("ddr3_queue.first.response"));
    EXPECT_EQ(65u, value("ddr3_queue.second.response"));
}

TEST(Ddr3Memory, Axi3RulesAreEnforced) {
    EXPECT_EQ(tlm::TLM_BURST_ERROR_RESPONSE, g_status["ddr3_rules.crosses_4k"]);
    EXPECT_EQ(tlm::TLM_BURST_ERROR_RESPONSE, g_status["ddr3_rules.17_beats"]);
    EXPECT_EQ(tlm::TLM_BURST_ERROR_RESPONSE, g_status["ddr3_rules.wider_than_port"]);
    EXPECT_EQ(tlm::TLM_BURST_ERROR_RESPONSE, g_status["ddr3_rules.wrap"]);
    EXPECT_EQ(tlm::TLM_BURST_ERROR_RESPONSE, g_status["ddr3_rules.streaming_width"]);
    EXPECT_EQ(tlm::TLM_COMMAND_ERROR_RESPONSE, g_status["ddr3_rules.ignore"]);
    EXPECT_EQ(tlm::TLM_ADDRESS_ERROR_RESPONSE, g_status["ddr3_rules.outside"]);
    // A foreign initiator without AXI attributes is a plain base-protocol initiator.
    EXPECT_EQ(tlm::TLM_OK_RESPONSE, g_status["ddr3_rules.no_attributes"]);
    EXPECT_EQ(1u, value("ddr3_rules.split_ok"));
}

TEST(Ddr3Memory, ByteEnablesAreHonoured) {
    EXPECT_EQ(tlm::TLM_OK_RESPONSE, g_status["ddr3_byte_enables.write"]);
    EXPECT_EQ(0x1100110011001100u, value("ddr3_byte_enables.pattern"));
}

}  // namespace
}  // namespace binofeat::model

int sc_main(int argc, char** argv) {
    using namespace binofeat::model;
    testing::InitGoogleTest(&argc, argv);
    const DdrConfig ddr3;
    std::vector<std::unique_ptr<Bench>> benches;
    benches.push_back(std::make_unique<Bench>("ideal_one_server", ideal(16), one_server));
    benches.push_back(std::make_unique<Bench>("ideal_queue", ideal(12), back_to_back));
    benches.push_back(std::make_unique<Bench>("ideal_priority", ideal(12), high_priority_second,
                                              low_priority_first));
    benches.push_back(std::make_unique<Bench>("ddr3_miss_then_write", ddr3, miss_then_write));
    benches.push_back(std::make_unique<Bench>("ddr3_hit", ddr3, miss_then_hit));
    benches.push_back(std::make_unique<Bench>("ddr3_queue", ddr3, two_reads_in_flight));
    benches.push_back(std::make_unique<Bench>("ddr3_rules", ddr3, axi3_rules));
    benches.push_back(std::make_unique<Bench>("ddr3_byte_enables", ddr3, byte_enables));
    g_value["factory.ideal_is_ideal"] =
        dynamic_cast<IdealDdr*>(benches[0]->ddr.get()) != nullptr ? 1 : 0;
    g_value["factory.ddr3_is_ddr3"] =
        dynamic_cast<Ddr3Memory*>(benches[3]->ddr.get()) != nullptr ? 1 : 0;
    try {
        DdrConfig unknown;
        unknown.model = "sdram";
        Clock pl(100);
        Stats stats;
        Tracer tracer;
        make_ddr("unknown", pl, unknown, AddressMap{}, stats, tracer);
    } catch (const std::invalid_argument&) {
        g_value["factory.unknown_throws"] = 1;
    }
    sc_core::sc_start();
    const sc_core::sc_time end = sc_core::sc_time_stamp();
    for (const auto& b : benches) g_figures[b->basename()] = b->ddr->figures(end);
    return RUN_ALL_TESTS();
}
