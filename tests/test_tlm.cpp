// The TLM-2.0 surfaces of the blocks, driven directly by a test initiator in one SystemC run:
// the Zynq memory path's timing on hand-computed cases (a read and a write through HP ports to
// an idle DDR3 device, the ideal model), the AXI3 rules it enforces (4 KB boundary, 16 beats,
// INCR only), byte enables, the multi buffer's memory map and its error responses, and
// register side effects at the end of the access. The checks run after sc_start (one
// elaboration per process), as GoogleTest cases over what the run recorded.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <cstring>
#include <map>
#include <string>

#include "common/axi.hpp"
#include "common/registers.hpp"
#include "ddr/ddr.hpp"
#include "multi_buffer/multi_buffer.hpp"

namespace binofeat::model {
namespace {

std::map<std::string, std::uint64_t> g_value;  // what the run measured, by case
std::map<std::string, tlm::tlm_response_status> g_status;

constexpr std::uint64_t kPl = 10000;  // ps per PL cycle at 100 MHz

struct Tester : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<Tester> hp0{"hp0"}, hp1{"hp1"}, ideal{"ideal"};
    tlm_utils::simple_initiator_socket<Tester> mb_write{"mb_write"}, mb_read{"mb_read"};
    tlm_utils::simple_initiator_socket<Tester> regs{"regs"};
    MultiBuffer& mb;

    Tester(sc_core::sc_module_name n, MultiBuffer& m) : sc_module(n), mb(m) {
        SC_HAS_PROCESS(Tester);
        SC_THREAD(run);
    }

    template <typename S>
    tlm::tlm_response_status raw(S& s, tlm::tlm_command cmd, std::uint64_t a, std::uint8_t* d,
                                 unsigned len, AxiAttributes* attr = nullptr,
                                 unsigned char* be = nullptr, unsigned be_len = 0,
                                 unsigned width = 0) {
        tlm::tlm_generic_payload p;
        p.set_command(cmd);
        p.set_address(a);
        p.set_data_ptr(d);
        p.set_data_length(len);
        p.set_streaming_width(width ? width : len);
        p.set_byte_enable_ptr(be);
        p.set_byte_enable_length(be_len);
        p.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        if (attr) p.set_extension(attr);
        sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
        s->b_transport(p, delay);
        if (attr) p.clear_extension(attr);
        sc_core::wait(delay);
        return p.get_response_status();
    }

    void run() {
        std::uint8_t buf[256] = {};
        // A 128-byte read through HP0 at cycle 0 and, after its response, a 128-byte write
        // through HP1 to another bank (docs/ddr.md has the arithmetic).
        const AxiMaster m{0, 8, 16, 8};
        Phases ph = transact_phases(hp0, tlm::TLM_READ_COMMAND, 0, buf, 128, &m);
        g_value["read_response"] = (sc_core::sc_time_stamp() + ph.response).value() / kPl;
        sc_core::wait(ph.response);
        const std::uint64_t before = sc_core::sc_time_stamp().value() / kPl;
        ph = transact_phases(hp1, tlm::TLM_WRITE_COMMAND, 0x1000, buf, 128, &m);
        g_value["write_issue"] = before;
        g_value["write_returns"] = sc_core::sc_time_stamp().value() / kPl;
        g_value["write_response"] = (sc_core::sc_time_stamp() + ph.response).value() / kPl;
        sc_core::wait(ph.response);
        // The ideal model: ceil(128 / 16) = 8 cycles of occupancy, then 30 of latency.
        const std::uint64_t t0 = sc_core::sc_time_stamp().value() / kPl;
        ph = transact_phases(ideal, tlm::TLM_READ_COMMAND, 0, buf, 128, &m);
        g_value["ideal_latency"] = (sc_core::sc_time_stamp() + ph.response).value() / kPl - t0;
        sc_core::wait(ph.response);

        // AXI3 rules, with the master's attributes attached.
        AxiAttributes a;
        a.beat_bytes = 8;
        a.beats = 16;
        g_status["crosses_4k"] = raw(hp0, tlm::TLM_READ_COMMAND, 0xFC0, buf, 128, &a);
        a.beats = 17;
        g_status["17_beats"] = raw(hp0, tlm::TLM_READ_COMMAND, 0x0, buf, 136, &a);
        a.beats = 16;
        a.burst = AxiAttributes::Burst::Wrap;
        g_status["wrap"] = raw(hp0, tlm::TLM_READ_COMMAND, 0x0, buf, 128, &a);
        g_status["no_attributes"] = raw(hp0, tlm::TLM_READ_COMMAND, 0xFC0, buf, 128);
        g_status["streaming_width"] =
            raw(hp0, tlm::TLM_WRITE_COMMAND, 0x0, buf, 128, nullptr, nullptr, 0, 8);
        g_status["outside"] = raw(hp0, tlm::TLM_READ_COMMAND, 0x0FFFFFF0, buf, 32);
        // burst_run splits at the boundary, so the same buffer goes through.
        burst_run(hp0, m, tlm::TLM_READ_COMMAND, 0xFC0, buf, 128);
        g_value["split_ok"] = 1;

        // Byte enables: only the enabled bytes of a write change memory.
        std::uint8_t ones[8];
        std::memset(ones, 0x11, 8);
        unsigned char be[2] = {TLM_BYTE_ENABLED, TLM_BYTE_DISABLED};
        std::uint8_t zero[8] = {};
        raw(hp0, tlm::TLM_WRITE_COMMAND, 0x2000, zero, 8);
        g_status["byte_enables"] =
            raw(hp0, tlm::TLM_WRITE_COMMAND, 0x2000, ones, 8, nullptr, be, 2);
        std::uint8_t back[8] = {};
        raw(hp0, tlm::TLM_READ_COMMAND, 0x2000, back, 8);
        std::uint64_t pattern = 0;
        for (int i = 0; i < 8; ++i) pattern = pattern << 8 | back[i];
        g_value["byte_enable_pattern"] = pattern;

        // The multi buffer as a memory: records in order, closed through the control word.
        const int s = mb.acquire(0, 0);
        const std::uint64_t base = static_cast<std::uint64_t>(s) * mb.section_bytes();
        Feature f{};
        f.x = 7;
        auto* fp = reinterpret_cast<std::uint8_t*>(&f);
        const unsigned rec = MultiBuffer::kRecordBytes;
        g_status["mb_record0"] = raw(mb_write, tlm::TLM_WRITE_COMMAND, base, fp, rec);
        g_status["mb_skip_slot"] = raw(mb_write, tlm::TLM_WRITE_COMMAND, base + 2 * rec, fp, rec);
        g_status["mb_read_on_write_port"] = raw(mb_write, tlm::TLM_READ_COMMAND, base, fp, rec);
        g_status["mb_partial_record"] = raw(mb_write, tlm::TLM_WRITE_COMMAND, base + rec, fp, 4);
        std::uint32_t offered = 3;
        g_status["mb_close"] = raw(mb_write, tlm::TLM_WRITE_COMMAND, mb.control_base() + 4 * s,
                                   reinterpret_cast<std::uint8_t*>(&offered), 4);
        mb.wait_frame(0);
        std::uint32_t count = 0;
        g_status["mb_count"] = raw(mb_read, tlm::TLM_READ_COMMAND, mb.control_base() + 4 * s,
                                   reinterpret_cast<std::uint8_t*>(&count), 4);
        g_value["mb_count"] = count;
        Feature got[2]{};
        auto* gp = reinterpret_cast<std::uint8_t*>(got);
        g_status["mb_read"] = raw(mb_read, tlm::TLM_READ_COMMAND, base, gp, rec);
        g_value["mb_read_x"] = static_cast<std::uint64_t>(got[0].x);
        g_status["mb_read_past_records"] = raw(mb_read, tlm::TLM_READ_COMMAND, base, gp, 2 * rec);
        g_status["mb_write_on_read_port"] = raw(mb_read, tlm::TLM_WRITE_COMMAND, base, gp, rec);

        // Registers: the write takes effect at the end of the access (8 cycles), not at the call.
        std::uint32_t v = 5;
        const std::uint64_t call = sc_core::sc_time_stamp().value() / kPl;
        g_status["reg_write"] =
            raw(regs, tlm::TLM_WRITE_COMMAND, 0x0, reinterpret_cast<std::uint8_t*>(&v), 4);
        g_value["reg_effect_after"] = g_value["reg_effect_at"] - call;
        unsigned char reg_be[4] = {TLM_BYTE_ENABLED, TLM_BYTE_ENABLED, 0, 0};
        g_status["reg_byte_enables"] =
            raw(regs, tlm::TLM_WRITE_COMMAND, 0x0, reinterpret_cast<std::uint8_t*>(&v), 4, nullptr,
                reg_be, 4);
        sc_core::sc_stop();
    }
};

// A block's register file behind its AXI-Lite socket.
struct RegisterBlock : sc_core::sc_module {
    tlm_utils::simple_target_socket<RegisterFile> regs{"regs"};
    RegisterFile file{{{0x0, "CTRL", Access::RW, 0, "test register"}}};
    explicit RegisterBlock(sc_core::sc_module_name n) : sc_module(n) {
        regs.register_b_transport(&file, &RegisterFile::b_transport);
        file.set_access_time(sc_core::sc_time(80, sc_core::SC_NS));
        file.on_write([](const std::string&, std::uint32_t) {
            g_value["reg_effect_at"] = sc_core::sc_time_stamp().value() / kPl;
        });
    }
};

}  // namespace
}  // namespace binofeat::model

using namespace binofeat::model;

TEST(MemoryPath, ReadThroughAnHpPortToAnIdleDevice) {
    // ACT at tick 0, RD at tRCD = 7, four bursts, data 14..30 tCK: the first beat at 26.25 ns
    // (PL edge 3), the last at 56.25 ns. The port's read channel carries 16 beats from cycle 3
    // to 19; the response 30 cycles later.
    EXPECT_EQ(49u, g_value["read_response"]);
}

TEST(MemoryPath, WriteCrossesItsPortFirst) {
    // Issued at 49: 16 beats on HP1's write channel, 49..65; the call returns at 65. The
    // controller takes it at 650 ns = tick 347 (rounded up); bank 1 is closed: ACT 347, WR 354
    // (and 358, 362, 366), data until 366 + CWL 6 + 4 = 376 tCK = 705 ns, edge 71; +30.
    EXPECT_EQ(49u, g_value["write_issue"]);
    EXPECT_EQ(65u, g_value["write_returns"]);
    EXPECT_EQ(101u, g_value["write_response"]);
}

TEST(MemoryPath, IdealModelIsOneServer) {
    EXPECT_EQ(38u, g_value["ideal_latency"]);
}

TEST(MemoryPath, Axi3RulesAreEnforced) {
    EXPECT_EQ(tlm::TLM_BURST_ERROR_RESPONSE, g_status["crosses_4k"]);
    EXPECT_EQ(tlm::TLM_BURST_ERROR_RESPONSE, g_status["17_beats"]);
    EXPECT_EQ(tlm::TLM_BURST_ERROR_RESPONSE, g_status["wrap"]);
    EXPECT_EQ(tlm::TLM_BURST_ERROR_RESPONSE, g_status["streaming_width"]);
    EXPECT_EQ(tlm::TLM_ADDRESS_ERROR_RESPONSE, g_status["outside"]);
    // A foreign initiator without AXI attributes is a plain base-protocol initiator.
    EXPECT_EQ(tlm::TLM_OK_RESPONSE, g_status["no_attributes"]);
    EXPECT_EQ(1u, g_value["split_ok"]);
}

TEST(MemoryPath, ByteEnablesAreHonoured) {
    EXPECT_EQ(tlm::TLM_OK_RESPONSE, g_status["byte_enables"]);
    EXPECT_EQ(0x1100110011001100u, g_value["byte_enable_pattern"]);
}

TEST(MultiBuffer, IsAMemoryWithErrorResponses) {
    EXPECT_EQ(tlm::TLM_OK_RESPONSE, g_status["mb_record0"]);
    EXPECT_EQ(tlm::TLM_ADDRESS_ERROR_RESPONSE, g_status["mb_skip_slot"]);
    EXPECT_EQ(tlm::TLM_COMMAND_ERROR_RESPONSE, g_status["mb_read_on_write_port"]);
    EXPECT_EQ(tlm::TLM_ADDRESS_ERROR_RESPONSE, g_status["mb_partial_record"]);
    EXPECT_EQ(tlm::TLM_OK_RESPONSE, g_status["mb_close"]);
    EXPECT_EQ(tlm::TLM_OK_RESPONSE, g_status["mb_count"]);
    EXPECT_EQ(1u, g_value["mb_count"]) << "one record stored of three offered";
    EXPECT_EQ(tlm::TLM_OK_RESPONSE, g_status["mb_read"]);
    EXPECT_EQ(7u, g_value["mb_read_x"]);
    EXPECT_EQ(tlm::TLM_ADDRESS_ERROR_RESPONSE, g_status["mb_read_past_records"]);
    EXPECT_EQ(tlm::TLM_COMMAND_ERROR_RESPONSE, g_status["mb_write_on_read_port"]);
}

TEST(Registers, EffectAtTheEndOfTheAccess) {
    EXPECT_EQ(tlm::TLM_OK_RESPONSE, g_status["reg_write"]);
    EXPECT_EQ(8u, g_value["reg_effect_after"]);
    EXPECT_EQ(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE, g_status["reg_byte_enables"]);
}

int sc_main(int argc, char** argv) {
    testing::InitGoogleTest(&argc, argv);
    Clock pl(100);
    Stats stats;
    Tracer tracer;
    AddressMap map;
    map.frame_bytes = 64 * 1024;
    DdrConfig ddr3_cfg;
    DdrConfig ideal_cfg;
    ideal_cfg.model = "ideal";
    Ddr ddr("ddr", pl, ddr3_cfg, map, stats, tracer);
    Ddr ideal("ideal", pl, ideal_cfg, map, stats, tracer);
    std::vector<binofeat::ImageFeatures> written;
    // Four records a section, monocular.
    MultiBuffer mb("multi_buffer", 4, false, stats, tracer,
                   [&written](binofeat::ImageFeatures&& f) { written.push_back(std::move(f)); });
    RegisterBlock block("block");
    Tester t("tester", mb);
    ddr.add_port("S_AXI_HP0", "tester");
    t.hp0.bind(ddr.axi);
    ddr.add_port("S_AXI_HP1", "tester");
    t.hp1.bind(ddr.axi);
    ideal.add_port("S_AXI_HP0", "tester");
    t.ideal.bind(ideal.axi);
    t.mb_write.bind(mb.fe2mb);
    t.mb_read.bind(mb.mb2me);
    t.regs.bind(block.regs);
    sc_core::sc_start();
    return RUN_ALL_TESTS();
}
