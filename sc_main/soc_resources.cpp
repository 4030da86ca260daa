// The SoC's resource rows (models/common/resources.hpp): each block's estimate, given its own
// configuration and, named, the facts of the rest of the SoC it is sized by.
#include "capture/capture_resources.hpp"
#include "common/resources.hpp"
#include "dma/dma_resources.hpp"
#include "feature_extractor/feature_extractor_resources.hpp"
#include "match_executor/match_executor_resources.hpp"
#include "multi_buffer/multi_buffer_resources.hpp"
#include "rectifier/rectifier_resources.hpp"
#include "soc_config.hpp"
#include "tx_fifo/tx_fifo_resources.hpp"

namespace binofeat::model {

std::vector<BlockCost> estimate_resources(const SocConfig& cfg) {
    // Every HP port has the shape of ddr.*.
    const AxiPortShape port{cfg.ddr.beat_bytes, cfg.ddr.burst_beats, cfg.ddr.outstanding};
    const int extractors = cfg.feature_extractor.count;
    const int records = cfg.algo.max_records;
    const int coordinates = cfg.coordinate_bits;  // a record's x and y, a result word's
    std::vector<BlockCost> out;
    out.push_back(capture_resources(cfg.capture, "L", cfg.width, cfg.height, port));
    if (cfg.binocular()) {
        out.push_back(capture_resources(cfg.capture, "R", cfg.width, cfg.height, port));
    }
    out.push_back(
        rectifier_resources(cfg.rectifier, cfg.width, cfg.height, extractors, cfg.cameras(), port));
    out.push_back(
        detector_resources(cfg.feature_extractor, cfg.width, cfg.height, cfg.algo.extractor));
    out.push_back(descriptor_resources(cfg.feature_extractor, cfg.width, cfg.height, coordinates,
                                       cfg.algo.extractor));
    out.push_back(multi_buffer_resources(records, coordinates, cfg.binocular(), extractors));
    out.push_back(match_executor_resources(cfg.match_executor, cfg.binocular(), coordinates,
                                           records, cfg.algo.match));
    out.push_back(tx_fifo_resources(cfg.tx_fifo));
    out.push_back(dma_resources(cfg.dma, port));
    return out;
}

Resources matcher(const std::vector<BlockCost>& blocks) {
    return find_block(blocks, "multi_buffer").r + find_block(blocks, "match_executor").r;
}

}  // namespace binofeat::model
