#include "config.hpp"

#include "io/algo_params.hpp"
#include "io/params.hpp"
#include "io/results.hpp"

namespace binofeat::model {

void register_params(ParamTable& t, SocConfig& c) {
    t.add("soc.mode", &c.mode, {"binocular", "monocular"}, "two cameras or one");
    // The windows need 2 x kBorder + 1 pixels each way; records have 10-bit coordinates.
    const int min_side = 2 * kBorder + 1;
    t.add("soc.width", &c.width, min_side, 1024, "px", "image width (10-bit record coordinates)");
    t.add("soc.height", &c.height, min_side, 1024, "px", "image height");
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
    t.add("camera.mode", &c.camera.mode, {"trigger", "free_running"},
          "trigger: the capture starts each frame when a bank is free; free_running: the sensor "
          "streams at its own rate");
    t.add("camera.pixels_per_clock", &c.camera.pixels_per_clock, 1, 2, "pixels",
          "8-bit grey pixels per PCLK (2: a 16-bit DVP data bus)");
    t.add("camera.exposure_us", &c.camera.exposure_us, 0, 1e7, "us",
          "trigger mode: from the trigger to the frame's VSYNC");
    t.add("camera.overlapped_exposure", &c.camera.overlapped_exposure,
          "trigger mode: true: a frame is exposed while the previous one is read out (frame n "
          "starts exposure_us after the later of its trigger and frame n-1's start, not before "
          "frame n-1's start + the frame period); false: the exposure starts only once frame "
          "n-1's last pixel has been read out");
    t.add("frame_buffers.banks", &c.frame_buffers.banks, 2, 8, "banks",
          "frame buffers per camera in DDR (2: ping-pong)");
    t.add("frame_buffers.policy", &c.frame_buffers.policy, {"drop_newest", "overwrite_oldest"},
          "a frame that finds no free bank is dropped, or overwrites the oldest waiting frame");
    t.add("dma.ring_bytes", &c.dma.ring_bytes, 256, 1 << 30, "bytes",
          "DDR result ring (multiple of the burst size)");
    t.add("camera.pclk_mhz", &c.camera.pclk_mhz, 1, 1000, "MHz", "DVP pixel clock");
    t.add("camera.hblank", &c.camera.hblank, 0, 100000, "pclk", "horizontal blanking per line");
    t.add("camera.vblank", &c.camera.vblank, 0, 100000, "lines", "vertical blanking per frame");
    t.add("camera.fps", &c.camera.fps, 0, 100000, "fps",
          "sensor frame-rate limit; 0: as fast as pclk and blanking allow (a faster limit is an "
          "error)");
    t.add("capture.fifo_lines", &c.capture.fifo_lines, 1, 1024, "lines",
          "line FIFO of each capture block");
    t.add("capture.cdc_cycles", &c.capture.cdc_cycles, 0, 100, "cycles",
          "clock-domain crossing from pclk into the PL");
    t.add("ddr.model", &c.ddr.model, {"ddr3", "ideal"},
          "ddr3: Zynq HP ports, DDR controller and a DDR3 device with banks, JEDEC timing and "
          "refresh; ideal: one bandwidth counter (ddr.bytes_per_cycle)");
    t.add_path("ddr.timing", &c.ddr.timing,
               "ddr3: DDR3 timing file (configs/ddr3/*.cfg); empty: the ZC706's DDR3-1066 x32");
    t.add("ddr.beat_bytes", &c.ddr.beat_bytes, 1, 128, "bytes",
          "AXI data width (ddr3: of each HP port, a power of two)");
    t.add("ddr.burst_beats", &c.ddr.burst_beats, 1, 256, "beats",
          "AXI burst length (ddr3: at most 16, AXI3)");
    t.add("ddr.bytes_per_cycle", &c.ddr.bytes_per_cycle, 0.01, 1024, "B/cycle",
          "ideal: DDR controller bandwidth at the PL clock");
    t.add("ddr.latency_cycles", &c.ddr.latency_cycles, 0, 100000, "cycles",
          "fixed latency of the interconnect and controller per transaction (ideal: the whole "
          "latency; ddr3: on top of the device's command timing)");
    t.add("ddr.outstanding", &c.ddr.outstanding, 1, 256, "bursts",
          "bursts one AXI master may have waiting for their response");
    t.add("rect.line_buffer_lines", &c.rect.line_buffer_lines, 1, 1024, "lines",
          "source rows the rectifier's line buffer holds");
    t.add_path("rect.calib", &c.rect.calib,
               "stereo calibration file (OpenCV YAML/XML); empty: identity");
    t.add("rect.frac_bits", &c.rect.frac_bits, 0, 8, "bits",
          "fraction bits of the rectification LUT");
    t.add("rect.map", &c.rect.map, {"lut_ddr", "lut_bram"},
          "a real map's LUT: read from DDR a row ahead of the output, or held on chip");
    t.add("rect.lut_fifo_rows", &c.rect.lut_fifo_rows, 1, 1024, "rows",
          "lut_ddr: LUT rows the rectifier fetches ahead of its output");
    t.add("fe.count", &c.fe.count, 1, 2, "extractors",
          "1: one extractor takes the left then the right image; 2: one per camera, in parallel");
    t.add("fe.pipeline_cycles", &c.fe.pipeline_cycles, 0, 100000, "cycles",
          "feature extractor pipeline depth after the window that completes a key point");
    t.add("me.cores", &c.me.cores, 1, 4096, "groups",
          "match-core groups (a trace and a stereo core each)");
    t.add("me.core_latency", &c.me.core_latency, 0, 100, "cycles",
          "match core latency after the last candidate");
    t.add("me.clear_cycles", &c.me.clear_cycles, 0, 100, "cycles", "CLEAR state length");
    t.add("me.tx_fifo_depth", &c.me.tx_fifo_depth, 1, 1 << 20, "words", "Tx FIFO depth");
    t.add("arm.clock_mhz", &c.arm.clock_mhz, 1, 5000, "MHz", "processor clock");
    t.add("arm.irq_latency_cycles", &c.arm.irq_latency_cycles, 0, 1e8, "cycles",
          "interrupt entry (processor cycles)");
    t.add("arm.per_packet_cycles", &c.arm.per_packet_cycles, 0, 1e8, "cycles",
          "software cost per UDP packet (processor cycles)");
    t.add("arm.per_result_cycles", &c.arm.per_result_cycles, 0, 1e6, "cycles",
          "software cost per result word (processor cycles)");
    t.add("arm.reg_access_cycles", &c.arm.reg_access_cycles, 0, 10000, "cycles",
          "AXI-Lite register access (PL cycles)");
    t.add("eth.rate_mbps", &c.eth.rate_mbps, 1, 100000, "Mb/s", "Ethernet line rate");
    t.add("eth.max_payload", &c.eth.max_payload, 18, 1472, "bytes", "UDP payload per packet");
    t.add("eth.queue_packets", &c.eth.queue_packets, 1, 4096, "packets", "MAC transmit queue");
    binofeat::register_params(t, c.algo, c.datapath_text);
}

void validate(SocConfig& c) {
    c.algo.extractor.datapath = c.datapath_text == "float" ? Datapath::Float : Datapath::Fixed;
    binofeat::validate(c.algo, c.width, c.height);
    // The table's range refuses 0 already; this guards a SocConfig built in code.
    if (c.me.cores < 1)
        throw ParamError("me.cores must be at least 1 (got " + std::to_string(c.me.cores) + ")");
    if (c.fe.count == 2 && !c.binocular())
        throw ParamError("fe.count=2 needs soc.mode=binocular (one extractor per camera)");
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
    const int per_packet = (c.eth.max_payload - static_cast<int>(kPayloadHeader)) / 8;
    if (per_packet < 1) throw ParamError("eth.max_payload is too small for one result");
}

}  // namespace binofeat::model
