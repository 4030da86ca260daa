// The figures of the whole run (models/common/figures.hpp): what the SoC's analysis
// (models/common/performance.hpp) makes of every block's record, the run's status and input, the
// resource estimate and the simulator's own speed; then every block's own figures, described in
// its folder. A block's figures go first: they name what the run-wide patterns
// (`stages.<block>.busy_cycles`) would otherwise describe in general terms.
#include "common/figures.hpp"
#include "multi_buffer/multi_buffer_figures.hpp"
#include "soc_config.hpp"

namespace binofeat::model {

namespace {

constexpr const char* kSoc = "soc";

void register_run_figures(FigureRegistry& r) {
    r.add("status", "",
          "ok, degraded (completed but lost data), unconverged (--frames auto reached its cap), "
          "unsustainable, stalled or interrupted (docs/timing.md, \"When a run stops\")",
          kSoc);
    r.add("reason", "", "why the run ended, naming each loss with its count", kSoc);
    r.add("mode", "", "binocular or monocular", kSoc);
    r.add("fps", "fps", "steady-state rate: frames leaving the bottleneck stage over the window",
          kSoc);
    r.add("frame_period_cycles", "cycles", "the steady-state frame period (1 / fps)", kSoc);
    r.add("exit_fps", "fps", "frames' last result bytes leaving the MAC over the same window",
          kSoc);
    r.add("bottleneck", "",
          "the block that sets the rate (highest busy share of the window; frame_buffers if none "
          "is saturated)",
          kSoc);
    r.add("measured_at", "", "the stage whose departures gave fps", kSoc);
    r.add("steady_state", "", "whether the run reached a steady state", kSoc);
    r.add("not_steady_because[]", "", "each reason the run did not reach a steady state", kSoc);
    r.add("window.first_frame", "frame", "the measurement window's first frame", kSoc);
    r.add("window.last_frame", "frame", "the measurement window's last frame", kSoc);
    r.add("window.start_cycle", "cycle", "the measurement window's start", kSoc);
    r.add("window.end_cycle", "cycle", "the measurement window's end", kSoc);
    r.add_distribution("latency_cycles", "cycles",
                       "frame latency, first pixel to last result byte, over finished frames",
                       kSoc);
    r.add("simulated_cycles", "cycles", "PL cycles simulated", kSoc);
    r.add("frames_processed", "frames", "processed frames that left the SoC", kSoc);
    r.add("frames_in_flight", "frames", "processed frames still in the SoC at the end", kSoc);
    r.add("matches", "matches", "matches the SoC sent over Ethernet", kSoc);
    const char* drops[][3] = {
        {"camera_frames_no_bank", "frames", "camera frames without a free bank"},
        {"camera_frames_overwritten", "frames", "camera frames overwritten"},
        {"camera_frames_overflow", "frames", "camera frames lost to a capture overflow"},
        {"capture_lost_lines", "lines", "capture lines lost"},
        {"records", "records", "key-point records a full section could not hold"},
        {"results", "words", "results the full result ring could not take"}};
    for (const auto& [kind, unit, what] : drops)
        r.add(std::string("drops.") + kind, unit,
              std::string(what) + " (a loss: the run is degraded)", kSoc);
}

void register_stage_figures(FigureRegistry& r) {
    const std::string s = "stages.<block>.";
    r.add(s + "busy_cycles", "cycles", "cycles the block was working (its VCD busy signal)", kSoc);
    r.add(s + "utilisation", "", "busy cycles / simulated cycles", kSoc);
    r.add(s + "window_utilisation", "",
          "busy share of the measurement window (the busiest part's, if busier)", kSoc);
    r.add(s + "busiest_part", "", "the part busier than the block itself over the window", kSoc);
    r.add(s + "rate_fps", "fps", "frames leaving the stage over the window", kSoc);
    r.add(s + "capacity_fps", "fps",
          "rate / window utilisation: what the stage alone could sustain", kSoc);
    r.add(s + "stalled_cycles{}", "", "no queue the block waited on was ever full", kSoc);
    r.add_distribution(s + "duration_cycles", "cycles", "the stage's per-frame span", kSoc);
}

void register_frame_figures(FigureRegistry& r) {
    const std::string f = "frames[].";
    r.add(f + "frame", "frame", "the processed frame's number", kSoc);
    r.add(f + "camera_frame", "frame", "the camera frame it was", kSoc);
    r.add(f + "first_pixel_cycle", "cycle", "its first pixel left the cameras", kSoc);
    r.add(f + "done", "", "whether its last result byte left the MAC", kSoc);
    r.add(f + "done_cycle", "cycle", "its last result byte left the MAC (null in flight)", kSoc);
    r.add(f + "latency_cycles", "cycles", "done_cycle - first_pixel_cycle (null in flight)", kSoc);
    r.add(f + "stages.<block>.<side>.start", "cycle", "the stage began image <side> (L, R)", kSoc);
    r.add(f + "stages.<block>.<side>.end", "cycle", "the stage finished image <side>", kSoc);
    r.add(f + "stages.<block>.start", "cycle", "the stage began the frame", kSoc);
    r.add(f + "stages.<block>.end", "cycle", "the stage finished the frame", kSoc);
}

void register_resource_figures(FigureRegistry& r) {
    const char* columns[][3] = {{"lut", "LUTs", "LUTs as logic"},
                                {"lutram", "LUTs", "LUTs as memory"},
                                {"ff", "FFs", "flip-flops"},
                                {"bram", "BRAM36", "36 Kb block RAMs (halves for 18 Kb)"},
                                {"dsp", "DSP48E1", "DSP slices"}};
    for (const auto& [key, unit, what] : columns) {
        const std::string k = key, u = unit, w = what;
        r.add("resources.blocks.<block>." + k, u, "the block's " + w + " (docs/resources.md)",
              kSoc);
        r.add("resources.matcher." + k, u,
              "Table 1's matcher row (multi buffer + match executor): " + w, kSoc);
        r.add("resources.total." + k, u, "every PL block: " + w, kSoc);
        r.add("resources.device.capacity." + k, u, "the XC7Z045's " + w, kSoc);
        r.add("resources.utilisation." + k, "", "total / capacity: " + w, kSoc);
    }
    r.add("resources.blocks.<block>.basis", "", "one line: what the block's figures count", kSoc);
    // The RTL co-simulation (<block>.implementation=rtl, docs/rtl.md).
    r.add("cosim.<block>.frames_compared", "frames",
          "frames (the extractor: images) whose ends the RTL and the TLM model both reported",
          kSoc);
    r.add("cosim.<block>.events_compared", "events",
          "events (frame starts, words, records, ends) paired between the RTL and the TLM model",
          kSoc);
    r.add("cosim.<block>.max_cycle_difference", "cycles",
          "largest difference between the cycle of an RTL event and the TLM model's", kSoc);
    r.add("cosim.<block>.first_difference", "",
          "the first paired event that differs in cycle, kind or value (null: none)", kSoc);
    r.add("cosim.<block>.unmatched_events", "events",
          "events one side reported and the other did not, before the run's last cycle", kSoc);
    for (const auto& [key, unit, what] : columns) {
        r.add("resources.synthesized.<block>." + std::string(key), unit,
              std::string("Yosys's ") + what + " of the block's RTL (synth/<block>.json)", kSoc);
    }
    r.add("resources.synthesized.<block>.parameters.<name>", "",
          "a synthesis parameter of the RTL Yosys synthesized", kSoc);
    r.add("resources.synthesized.<block>.config", "",
          "the configuration scripts/synth.sh took the parameters from", kSoc);
    r.add("resources.synthesized.<block>.yosys_version", "", "the Yosys that synthesized it", kSoc);
    for (const auto& [key, unit, what] : columns) {
        r.add("resources.synthesized.<block>.model." + std::string(key), unit,
              std::string("the model's ") + what + " of the same hardware", kSoc);
    }
    r.add("resources.synthesized.<block>.model_blocks[]", "",
          "the model's blocks that hardware is (resources.blocks)", kSoc);
    r.add("resources.synthesized.<block>.same_design_point", "",
          "whether this run's configuration gives the block the synthesized parameters", kSoc);
    r.add("resources.device.part", "", "the device", kSoc);
    r.add("resources.fits", "", "whether the design fits the device", kSoc);
    r.add("resources.exceeds[]", "", "the columns over the device's capacity", kSoc);
}

void register_host_figures(FigureRegistry& r) {
    r.add("trace.start_cycle", "cycle", "--vcd: the trace's first cycle", kSoc);
    r.add("trace.end_cycle", "cycle", "--vcd: the trace's last cycle (null: to the end)", kSoc);
    r.add("trace.changes", "changes", "--vcd: value changes written", kSoc);
    r.add("trace.late_changes", "changes",
          "--vcd: changes that arrived after their time was written (0 unless a model is wrong)",
          kSoc);
    r.add("trace.peak_buffered_changes", "changes", "--vcd: the most changes held at once", kSoc);
    r.add("input", "", "what the cameras saw", kSoc);
    r.add("inputs.truncated", "inputs", "inputs that ended before their own header said", kSoc);
    r.add("inputs.truncated_inputs[]", "", "one line per truncated input", kSoc);
    r.add("accuracy.tolerance_px", "px", "--accuracy: how near the ground truth is correct", kSoc);
    for (const char* kind : {"stereo", "trace"}) {
        const std::string a = std::string("accuracy.") + kind + ".";
        r.add(a + "matches", "matches", std::string("--accuracy: ") + kind + " matches", kSoc);
        r.add(a + "correct", "matches", "--accuracy: matches within tolerance_px", kSoc);
        r.add(a + "correspondences", "points",
              "--accuracy: key points that had a correct partner to find", kSoc);
        r.add(a + "precision", "", "--accuracy: correct / matches", kSoc);
        r.add(a + "recall", "", "--accuracy: correct / correspondences", kSoc);
    }
    const char* simulator[][3] = {
        {"wall_seconds", "s", "the simulation loop's wall time"},
        {"simulated_cycles_per_second", "cycles/s", "simulated PL cycles per wall second"},
        {"frames_per_wall_second", "fps", "processed frames per wall second"},
        {"simulation_thread_cpu_seconds", "s", "CPU time of the simulation thread"},
        {"worker_cpu_seconds", "s", "CPU time of the worker threads' tasks"},
        {"threads", "threads", "--threads"},
        {"extractor_rows_from_workers", "", "the share of extractor rows the workers had found"}};
    for (const auto& [key, unit, what] : simulator)
        r.add(std::string("simulator.") + key, unit, what, "simulator");
}

}  // namespace

void register_figures(FigureRegistry& registry, const SocConfig& c) {
    register_figures(registry, c.camera);
    register_figures(registry, c.capture);
    register_figures(registry, c.frame_buffers);
    register_figures(registry, c.ddr);
    register_figures(registry, c.rectifier);
    register_figures(registry, c.feature_extractor);
    register_multi_buffer_figures(registry);
    register_figures(registry, c.match_executor);
    register_figures(registry, c.tx_fifo);
    register_figures(registry, c.dma);
    register_figures(registry, c.arm);
    register_figures(registry, c.ethernet);
    register_run_figures(registry);
    register_stage_figures(registry);
    register_frame_figures(registry);
    register_resource_figures(registry);
    register_host_figures(registry);
}

}  // namespace binofeat::model
