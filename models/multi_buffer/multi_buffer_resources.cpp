#include "multi_buffer/multi_buffer_resources.hpp"

#include "common/resource_primitives.hpp"
#include "multi_buffer/multi_buffer_sections.hpp"

namespace binofeat::model {

using namespace fabric;

BlockCost multi_buffer_resources(int section_records, int coordinate_bits, bool binocular,
                                 int writers) {
    constexpr int sections = kMultiBufferSections;
    const int record_width = record_bits(coordinate_bits);
    const std::uint64_t records = static_cast<std::uint64_t>(section_records);
    const int record_address_bits = address_bits(records);
    const int count_bits = unsigned_bits(records);
    const int readers = binocular ? 3 : 2;  // RP, RL (, RR)
    Resources r;
    r.bram += sections * bram36_for(records, record_width);
    r += counter(record_address_bits) * writers;
    if (writers > 1) r += mux(writers, record_width) * sections;
    r += counter(record_address_bits) * readers;
    r += mux(readers, record_address_bits) * sections;  // each section's read address
    r += mux(sections, record_width) * readers +
         flip_flops(static_cast<double>(record_width) * readers);
    // Record counts of the sections: one quad-port distributed RAM (RAM32M: 32 x 2 bits, a
    // write port and three read ports) per 2 bits.
    r.lutram += 4.0 * ((count_bits + 1) / 2);
    r += flip_flops(3.0 * unsigned_bits(sections - 1)) + logic_luts(2.0 * sections) +
         flip_flops(2.0 * sections);  // roles
    r += stream_handshake() * (writers + 1);
    return {"multi_buffer", r,
            std::to_string(sections) + " sections x " + std::to_string(records) + " x " +
                std::to_string(record_width) + " b, " + std::to_string(readers) + " read ports (" +
                std::to_string(sections) + ":1 muxes), " + std::to_string(writers) +
                " write port(s)"};
}

}  // namespace binofeat::model
