// The SoC's DDR address map and its AXI masters' IDs, shared by the memory and every master.
#pragma once

#include <cstdint>

namespace binofeat::model {

// The AXI masters, by ID.
namespace axi_id {
constexpr unsigned capture_L = 0, capture_R = 1, rectifier = 2, dma = 3, arm = 4;
}

// Address map: the frame banks (`banks` per camera) from 0, the result ring at kResultBase,
// the rectification LUTs (one per camera, `lut_bytes` each) at kLutBase.
struct AddressMap {
    std::uint64_t frame_bytes = 0;
    int banks = 2;
    std::uint64_t result_bytes = 1 << 20;
    std::uint64_t lut_bytes = 0;
    std::uint64_t bank(int camera, int b) const {
        return (static_cast<std::uint64_t>(camera) * static_cast<std::uint64_t>(banks) +
                static_cast<std::uint64_t>(b)) *
               frame_bytes;
    }
    std::uint64_t frames_bytes() const {
        return 2 * static_cast<std::uint64_t>(banks) * frame_bytes;
    }
    std::uint64_t lut(int camera) const {
        return kLutBase + static_cast<std::uint64_t>(camera) * lut_bytes;
    }
    static constexpr std::uint64_t kResultBase = 0x10000000;
    static constexpr std::uint64_t kLutBase = 0x20000000;
};

}  // namespace binofeat::model
