// The multi buffer's FPGA resources (plain C++, no SystemC; docs/resources.md).
#pragma once

#include "common/resources.hpp"

namespace binofeat::model {

// Row "multi_buffer": kMultiBufferSections sections of `section_records` key-point records
// (algo.max_records) of 128 + 2 x `coordinate_bits` bits (soc.coordinate_bits) in block RAM, the
// write ports of the `writers` extractors (feature_extractor.count), the read ports (RP and RL,
// and RR when `binocular`) with their section muxes, the record counts and the sections' roles.
BlockCost multi_buffer_resources(int section_records, int coordinate_bits, bool binocular,
                                 int writers);

}  // namespace binofeat::model
