// The SoC's configuration: the SoC-wide facts (mode, image size, PL clock, the run's guards), each
// block's own configuration (models/<block>/<block>_config.hpp) and the algorithm's parameters.
// register_params() binds them to --set names (the block's instance name as the section, the
// short section names as aliases); docs/parameters.md lists them.
#pragma once

#include <cstdint>
#include <string>

#include "algorithm/feature.hpp"
#include "arm/arm_config.hpp"
#include "camera/camera_config.hpp"
#include "capture/capture_config.hpp"
#include "ddr/ddr_config.hpp"
#include "dma/dma_config.hpp"
#include "ethernet/ethernet_config.hpp"
#include "feature_extractor/feature_extractor_config.hpp"
#include "frame_buffers/frame_buffers_config.hpp"
#include "match_executor/match_executor_config.hpp"
#include "rectifier/rectifier_config.hpp"
#include "tx_fifo/tx_fifo_config.hpp"

namespace binofeat {
class ParamTable;
}

namespace binofeat::model {

struct SocConfig {
    std::string mode = "binocular";  // or "monocular"
    int width = 640;
    int height = 480;
    int coordinate_bits = kPaperCoordinateBits;  // of a record's x and y and of a result word's
    double pl_clock_mhz = 100;
    bool check_mode = false;           // the cycle-level twin of the processing chain
    int check_inject_cycles = 0;       // test only: a fault injected into the twin
    int watchdog_lost_frames = 8;      // consecutive lost frames with no progress: stop
    std::int64_t watchdog_cycles = 0;  // no block active this long: stop (0: automatic)
    CameraConfig camera;
    FrameBuffersConfig frame_buffers;
    CaptureConfig capture;
    DdrConfig ddr;
    RectifierConfig rectifier;
    FeatureExtractorConfig feature_extractor;
    MatchExecutorConfig match_executor;
    TxFifoConfig tx_fifo;
    DmaConfig dma;
    ArmConfig arm;
    EthernetConfig ethernet;
    AlgoParams algo;  // algo.max_records is the multi-buffer section size
    std::string datapath_text = "fixed";

    bool binocular() const { return mode == "binocular"; }
    int cameras() const { return binocular() ? 2 : 1; }
};

void register_params(ParamTable& t, SocConfig& c);
// Describes every figure of stats.json: each block's own, then the run's (soc_figures.cpp).
void register_figures(FigureRegistry& registry, const SocConfig& c);
// The short section names of earlier versions, kept as aliases: rect.*, fe.*, me.*, eth.* and
// me.tx_fifo_depth (tx_fifo.depth).
void register_aliases(ParamTable& t);
// Cross-field checks; throws ParamError naming the problem. Call after all --set.
void validate(SocConfig& c);

}  // namespace binofeat::model
