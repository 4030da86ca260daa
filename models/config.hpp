// Typed configuration of every block of the SoC, each field with its default and unit.
// register_params() binds them to --set names; docs/parameters.md lists them.
#pragma once

#include <cstdint>
#include <string>

#include "algorithm/feature.hpp"

namespace binofeat {
class ParamTable;
}

namespace binofeat::model {

struct CameraConfig {
    std::string mode = "trigger";  // or "free_running"
    double pclk_mhz = 96;          // DVP pixel clock
    int pixels_per_clock = 1;      // 8-bit pixels per PCLK (2: a 16-bit DVP bus)
    int hblank = 16;               // pclk cycles of horizontal blanking per line
    int vblank = 10;               // blank lines per frame (at least)
    double fps = 0;            // sensor's frame-rate limit; 0: as fast as pclk and blanking allow
    double exposure_us = 100;  // trigger mode: trigger to the frame's VSYNC
    // Trigger mode: the sensor exposes the next frame while it reads out the previous one
    // (false: only once the previous frame's last pixel has left).
    bool overlapped_exposure = true;
    bool triggered() const { return mode == "trigger"; }
};

struct FrameBufferConfig {
    int banks = 2;                       // frame buffers per camera (2: ping-pong)
    std::string policy = "drop_newest";  // or "overwrite_oldest" (a full set of banks)
};

struct CaptureConfig {
    int fifo_lines = 2;  // line FIFO between DVP and AXI
    int cdc_cycles = 2;  // PL cycles to cross from the pixel clock
};

struct AxiDdrConfig {
    std::string model = "ddr3";   // or "ideal" (one bandwidth counter)
    std::string timing;           // ddr3: DDR3 timing file; empty: the built-in ZC706 part
    int beat_bytes = 8;           // AXI data width (ddr3: the HP ports' width)
    int burst_beats = 16;         // AXI burst length (ddr3: at most 16, AXI3)
    double bytes_per_cycle = 16;  // ideal: DDR controller bandwidth at the PL clock
    int latency_cycles = 30;      // fixed latency of interconnect and controller (PL cycles)
    int outstanding = 8;          // bursts one master may have in flight
    bool ddr3() const { return model == "ddr3"; }
};

struct RectifierConfig {
    int line_buffer_lines = 48;   // source rows the rectifier holds
    std::string calib;            // OpenCV stereo calibration; empty: identity maps
    int frac_bits = 4;            // LUT fraction bits
    std::string map = "lut_ddr";  // where a real map's LUT lives: "lut_ddr" or "lut_bram"
    int lut_fifo_rows = 4;        // lut_ddr: LUT rows fetched ahead of the output engine
};

struct ExtractorConfig {
    int pipeline_cycles = 20;  // Hessian cores + NMS + compare pipeline depth
    int count = 1;             // extractors: 1 (left then right) or 2 (one per camera)
};

struct MatcherConfig {
    int cores = 8;         // match-core groups (one T and one S core each)
    int core_latency = 2;  // XOR/popcount tree + compare, after the last candidate
    int clear_cycles = 1;
    int tx_fifo_depth = 512;  // 64-bit result words
};

struct ArmConfig {
    double clock_mhz = 667;
    int irq_latency_cycles = 300;  // interrupt entry, ARM cycles
    int per_packet_cycles = 1500;  // software cost per UDP packet, ARM cycles
    int per_result_cycles = 4;     // per result word copied into a packet, ARM cycles
    int reg_access_cycles = 8;     // AXI-Lite access, PL cycles
};

struct EthernetConfig {
    double rate_mbps = 1000;
    int max_payload = 1472;  // UDP payload bytes per packet
    int queue_packets = 16;  // MAC transmit queue
};

struct DmaConfig {
    int ring_bytes = 1 << 20;  // DDR result ring the ARM reads from
};

struct SocConfig {
    std::string mode = "binocular";  // or "monocular"
    int width = 640;
    int height = 480;
    double pl_clock_mhz = 100;
    bool check_mode = false;           // the cycle-level twin of the processing chain
    int check_inject_cycles = 0;       // test only: a fault injected into the twin
    int watchdog_lost_frames = 8;      // consecutive lost frames with no progress: stop
    std::int64_t watchdog_cycles = 0;  // no block active this long: stop (0: automatic)
    CameraConfig camera;
    FrameBufferConfig frame_buffers;
    CaptureConfig capture;
    AxiDdrConfig ddr;
    RectifierConfig rect;
    ExtractorConfig fe;
    MatcherConfig me;
    DmaConfig dma;
    ArmConfig arm;
    EthernetConfig eth;
    AlgoParams algo;  // algo.max_records is the multi-buffer section size
    std::string datapath_text = "fixed";

    bool binocular() const { return mode == "binocular"; }
    int cameras() const { return binocular() ? 2 : 1; }
};

void register_params(ParamTable& t, SocConfig& c);
// Cross-field checks; throws ParamError naming the problem. Call after all --set.
void validate(SocConfig& c);

}  // namespace binofeat::model
