// The TLM-2.0 surfaces of the blocks, driven directly by a test initiator in one SystemC run:
// the multi buffer's memory map and its error responses, and register side effects at the end
// of the access (the memory path's are in tests/models/ddr/test_ddr.cpp). The checks run after
// sc_start (one elaboration per process), as GoogleTest cases over what the run recorded.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <map>
#include <string>
#include <vector>

#include "common/registers.hpp"
#include "common/stats.hpp"
#include "common/tracer.hpp"
#include "multi_buffer/multi_buffer.hpp"
#include "raw_transaction.hpp"

namespace binofeat::model {
namespace {

std::map<std::string, std::uint64_t> g_value;  // what the run measured, by case
std::map<std::string, tlm::tlm_response_status> g_status;

constexpr std::uint64_t kPl = 10000;  // ps per PL cycle at 100 MHz

struct Tester : sc_core::sc_module {
    tlm_utils::simple_initiator_socket<Tester> mb_write{"mb_write"}, mb_read{"mb_read"};
    tlm_utils::simple_initiator_socket<Tester> regs{"regs"};
    MultiBuffer& mb;

    Tester(sc_core::sc_module_name n, MultiBuffer& m) : sc_module(n), mb(m) {
        SC_HAS_PROCESS(Tester);
        SC_THREAD(run);
    }

    void run() {
        // The multi buffer as a memory: records in order, closed through the control word.
        const int s = mb.acquire(0, 0);
        const std::uint64_t base = static_cast<std::uint64_t>(s) * mb.section_bytes();
        Feature f{};
        f.x = 7;
        auto* fp = reinterpret_cast<std::uint8_t*>(&f);
        const unsigned rec = MultiBuffer::kRecordBytes;
        g_status["mb_record0"] =
            test::raw_transaction(mb_write, tlm::TLM_WRITE_COMMAND, base, fp, rec);
        g_status["mb_skip_slot"] =
            test::raw_transaction(mb_write, tlm::TLM_WRITE_COMMAND, base + 2 * rec, fp, rec);
        g_status["mb_read_on_write_port"] =
            test::raw_transaction(mb_write, tlm::TLM_READ_COMMAND, base, fp, rec);
        g_status["mb_partial_record"] =
            test::raw_transaction(mb_write, tlm::TLM_WRITE_COMMAND, base + rec, fp, 4);
        std::uint32_t offered = 3;
        g_status["mb_close"] =
            test::raw_transaction(mb_write, tlm::TLM_WRITE_COMMAND, mb.control_base() + 4 * s,
                                  reinterpret_cast<std::uint8_t*>(&offered), 4);
        mb.wait_frame(0);
        std::uint32_t count = 0;
        g_status["mb_count"] =
            test::raw_transaction(mb_read, tlm::TLM_READ_COMMAND, mb.control_base() + 4 * s,
                                  reinterpret_cast<std::uint8_t*>(&count), 4);
        g_value["mb_count"] = count;
        Feature got[2]{};
        auto* gp = reinterpret_cast<std::uint8_t*>(got);
        g_status["mb_read"] = test::raw_transaction(mb_read, tlm::TLM_READ_COMMAND, base, gp, rec);
        g_value["mb_read_x"] = static_cast<std::uint64_t>(got[0].x);
        g_status["mb_read_past_records"] =
            test::raw_transaction(mb_read, tlm::TLM_READ_COMMAND, base, gp, 2 * rec);
        g_status["mb_write_on_read_port"] =
            test::raw_transaction(mb_read, tlm::TLM_WRITE_COMMAND, base, gp, rec);

        // Registers: the write takes effect at the end of the access (8 cycles), not at the call.
        std::uint32_t v = 5;
        const std::uint64_t call = sc_core::sc_time_stamp().value() / kPl;
        g_status["reg_write"] = test::raw_transaction(regs, tlm::TLM_WRITE_COMMAND, 0x0,
                                                      reinterpret_cast<std::uint8_t*>(&v), 4);
        g_value["reg_effect_after"] = g_value["reg_effect_at"] - call;
        unsigned char reg_be[4] = {TLM_BYTE_ENABLED, TLM_BYTE_ENABLED, 0, 0};
        g_status["reg_byte_enables"] =
            test::raw_transaction(regs, tlm::TLM_WRITE_COMMAND, 0x0,
                                  reinterpret_cast<std::uint8_t*>(&v), 4, {nullptr, reg_be, 4});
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
    Stats stats;
    Tracer tracer;
    std::vector<binofeat::ImageFeatures> written;
    // Four records a section, monocular.
    MultiBuffer mb("multi_buffer", 4, false, stats, tracer,
                   [&written](binofeat::ImageFeatures&& f) { written.push_back(std::move(f)); });
    RegisterBlock block("block");
    Tester t("tester", mb);
    t.mb_write.bind(mb.fe2mb);
    t.mb_read.bind(mb.mb2me);
    t.regs.bind(block.regs);
    sc_core::sc_start();
    return RUN_ALL_TESTS();
}
