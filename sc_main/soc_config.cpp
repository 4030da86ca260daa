#include "soc_config.hpp"

#include "common/address_map.hpp"
#include "feature_extractor/feature_extractor_verilated.hpp"
#include "io/algo_params.hpp"
#include "io/params.hpp"
#include "io/results.hpp"
#include "match_executor/match_executor_verilated.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, SocConfig& c) {
    t.add("soc.mode", &c.mode, {"binocular", "monocular"}, "two cameras or one");
    // The windows need 2 x kBorder + 1 pixels each way; a record's coordinates take the widest
    // image of soc.coordinate_bits (validate).
    const int min_side = 2 * kBorder + 1, max_side = 1 << kMaxCoordinateBits;
    t.add("soc.width", &c.width, min_side, max_side, "px",
          "image width (at most 2^soc.coordinate_bits)");
    t.add("soc.height", &c.height, min_side, max_side, "px",
          "image height (at most 2^soc.coordinate_bits)");
    t.add("soc.coordinate_bits", &c.coordinate_bits, kMinCoordinateBits, kMaxCoordinateBits, "bits",
          "bits of a record's x and y and of a result word's coordinates (the paper's 10)");
    t.add("soc.pl_clock_mhz", &c.pl_clock_mhz, 1, 1000, "MHz", "programmable-logic clock");
    t.add("soc.check_mode", &c.check_mode,
          "check mode: the processing chain (rectifier output, feature extractor, match "
          "executor) as its cycle-level twin, clocked signals and one method per block");
    t.add("soc.check_inject_cycles", &c.check_inject_cycles, 0, 1000, "cycles",
          "test only: cycles the twin's match FSM adds to each frame (a fault the comparison "
          "of the modes must catch)");
    t.add("soc.watchdog_lost_frames", &c.watchdog_lost_frames, 1, 1000000, "frames",
          "stop as unsustainable after this many consecutive frames lost with no progress");
    t.add("soc.watchdog_cycles", &c.watchdog_cycles, 0, 1e15, "cycles",
          "stop as stalled when no block has worked this long (0: 4 x the longer of a camera "
          "frame and the extractor's frame)");
    register_params(t, c.camera);
    register_params(t, c.capture);
    register_params(t, c.frame_buffers);
    register_params(t, c.ddr);
    register_params(t, c.rectifier);
    register_params(t, c.feature_extractor);
    register_params(t, c.match_executor);
    register_params(t, c.tx_fifo);
    register_params(t, c.dma);
    register_params(t, c.arm);
    register_params(t, c.ethernet);
    binofeat::register_params(t, c.algo, c.datapath_text);
    register_aliases(t);
}

void register_aliases(ParamTable& t) {
    t.alias("me.tx_fifo_depth", "tx_fifo.depth");
    t.alias("rect.", "rectifier.");
    t.alias("fe.", "feature_extractor.");
    t.alias("me.", "match_executor.");
    t.alias("eth.", "ethernet.");
}

namespace {

// What must fit a record's and a result word's coordinates of soc.coordinate_bits: the image's
// sides, and the stereo checks' limits (compared with the difference of two coordinates).
void validate_coordinates(const SocConfig& c) {
    const std::string carry =
        " (records carry " + std::to_string(c.coordinate_bits) + "-bit coordinates)";
    const std::pair<const char*, int> sides[] = {{"soc.width", c.width}, {"soc.height", c.height}};
    for (const auto& [name, side] : sides) {
        if (side > (1 << c.coordinate_bits))
            throw ParamError(std::string(name) + "=" + std::to_string(side) +
                             " needs soc.coordinate_bits >= " +
                             std::to_string(coordinate_bits_for(side)) + carry);
    }
    const std::pair<const char*, int> limits[] = {
        {"algo.parallel_tolerance", c.algo.match.parallel_tolerance},
        {"algo.max_disparity", c.algo.match.max_disparity}};
    for (const auto& [name, limit] : limits) {
        if (limit >= (1 << c.coordinate_bits))
            throw ParamError(std::string(name) + "=" + std::to_string(limit) +
                             " needs soc.coordinate_bits >= " +
                             std::to_string(coordinate_bits_for(limit + 1)) + carry);
    }
}

// The frame banks lie below the result ring (AddressMap); only images over 4096x4096 reach it.
void validate_frame_banks(const SocConfig& c) {
    AddressMap map;
    map.frame_bytes = static_cast<std::uint64_t>(c.width) * static_cast<std::uint64_t>(c.height);
    map.banks = c.frame_buffers.banks;
    if (map.frames_bytes() > AddressMap::kResultBase)
        throw ParamError("soc.width x soc.height = " + std::to_string(c.width) + "x" +
                         std::to_string(c.height) +
                         " with frame_buffers.banks=" + std::to_string(c.frame_buffers.banks) +
                         ": the frame banks take " + std::to_string(map.frames_bytes() >> 20) +
                         " MiB, more than the " + std::to_string(AddressMap::kResultBase >> 20) +
                         " MiB below the result ring");
}

}  // namespace

void validate(SocConfig& c) {
    c.algo.extractor.datapath = c.datapath_text == "float" ? Datapath::Float : Datapath::Fixed;
    validate_coordinates(c);
    validate_frame_banks(c);
    binofeat::validate(c.algo, c.width, c.height);
    // The table's range refuses 0 already; this guards a SocConfig built in code.
    if (c.match_executor.cores < 1)
        throw ParamError("match_executor.cores must be at least 1 (got " +
                         std::to_string(c.match_executor.cores) + ")");
    if (c.feature_extractor.count == 2 && !c.binocular())
        throw ParamError(
            "feature_extractor.count=2 needs soc.mode=binocular (one extractor per camera)");
    if (c.ddr.ddr3()) {
        if (c.ddr.burst_beats > 16)
            throw ParamError("ddr.burst_beats=" + std::to_string(c.ddr.burst_beats) +
                             " exceeds the 16 beats of an AXI3 burst on a Zynq HP port");
        if ((c.ddr.beat_bytes & (c.ddr.beat_bytes - 1)) != 0)
            throw ParamError("ddr.beat_bytes=" + std::to_string(c.ddr.beat_bytes) +
                             " is not a power of two (an AXI data width)");
    }
    const int burst = c.ddr.beat_bytes * c.ddr.burst_beats;
    if (c.dma.ring_bytes % burst != 0)
        throw ParamError("dma.ring_bytes=" + std::to_string(c.dma.ring_bytes) +
                         " is not a multiple of the burst size (" + std::to_string(burst) +
                         " bytes)");
    if (c.match_executor.implementation == "rtl") {
        if (c.check_mode)
            throw ParamError(
                "match_executor.implementation=rtl and soc.check_mode=true are two different "
                "checks of the model: run them apart");
        const std::string problem = verilated_match_problem(
            {c.match_executor.cores, c.match_executor.core_latency, c.match_executor.clear_cycles,
             c.algo.max_records, c.match_executor.rtl_injected_stage, c.coordinate_bits});
        if (!problem.empty()) throw ParamError(problem);
    } else if (c.match_executor.rtl_injected_stage) {
        throw ParamError(
            "match_executor.rtl_injected_stage needs match_executor.implementation=rtl");
    }
    if (c.feature_extractor.implementation == "rtl") {
        if (c.check_mode)
            throw ParamError(
                "feature_extractor.implementation=rtl and soc.check_mode=true are two different "
                "checks of the model: run them apart");
        const FixedPointFormat defaults;
        const ExtractorParams& e = c.algo.extractor;
        if (e.datapath != Datapath::Fixed || e.omega != ExtractorParams{}.omega ||
            e.fx.inv_area_shift != defaults.inv_area_shift ||
            e.fx.response_frac_bits != defaults.response_frac_bits ||
            e.fx.omega_frac_bits != defaults.omega_frac_bits)
            throw ParamError(
                "feature_extractor.implementation=rtl: the RTL has the default fixed-point "
                "datapath (algo.datapath, omega, inv_area_shift, response_frac_bits, "
                "omega_frac_bits)");
        const std::string problem =
            verilated_feature_problem({c.width, c.height, e.fx.integral_bits,
                                       c.feature_extractor.rtl_injected_stage, c.coordinate_bits});
        if (!problem.empty()) throw ParamError(problem);
    } else if (c.feature_extractor.rtl_injected_stage) {
        throw ParamError(
            "feature_extractor.rtl_injected_stage needs feature_extractor.implementation=rtl");
    }
    const int per_packet = (c.ethernet.max_payload - static_cast<int>(kPayloadHeader)) / 8;
    if (per_packet < 1) throw ParamError("ethernet.max_payload is too small for one result");
}

}  // namespace binofeat::model
