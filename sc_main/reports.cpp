#include "reports.hpp"

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <optional>

#include "common/figures.hpp"
#include "io/io.hpp"
#include "synthesized.hpp"

namespace binofeat::sim {

namespace {

using Json = nlohmann::ordered_json;

Json resources_json(const model::Resources& resources) {
    return Json{{"lut", resources.lut},
                {"lutram", resources.lutram},
                {"ff", resources.ff},
                {"bram", resources.bram},
                {"dsp", resources.dsp}};
}

// stats.json's "resources": each block's cost and its basis (and Yosys's figures of its RTL), the
// matcher's, the total against the device.
Json resources_document(const std::vector<model::BlockCost>& cost, const RunFigures& figures,
                        const model::SocConfig& configuration) {
    const model::Resources& used = figures.used;
    const model::Device& device = figures.device;
    Json blocks = Json::object();
    for (const model::BlockCost& block : cost) {
        blocks[block.block] = resources_json(block.r);
        blocks[block.block]["basis"] = block.basis;
    }
    // Yosys's figures of each RTL block, beside the model's estimate of the same hardware (the
    // model's blocks named as the RTL block, or inside it: feature_extractor.detector, ...).
    Json synthesized = Json::object();
    for (const std::string& rtl : model::synthesized_blocks()) {
        Json s = model::synthesized_figures(rtl, configuration);
        model::Resources estimate;
        Json covered = Json::array();
        for (const model::BlockCost& block : cost) {
            if (block.block == rtl || block.block.rfind(rtl + ".", 0) == 0) {
                estimate = estimate + block.r;
                covered.push_back(block.block);
            }
        }
        s["model"] = resources_json(estimate);
        s["model_blocks"] = covered;
        synthesized[rtl] = s;
    }
    return {{"blocks", blocks},
            {"synthesized", synthesized},
            {"matcher", resources_json(model::matcher(cost))},
            {"total", resources_json(used)},
            {"device", {{"part", device.part}, {"capacity", resources_json(device.capacity)}}},
            {"utilisation",
             {{"lut", (used.lut + used.lutram) / device.capacity.lut},
              {"lutram", used.lutram / device.capacity.lutram},
              {"ff", used.ff / device.capacity.ff},
              {"bram", used.bram / device.capacity.bram},
              {"dsp", used.dsp / device.capacity.dsp}}},
            {"fits", figures.exceeded.empty()},
            {"exceeds", figures.exceeded}};
}

std::uint64_t lost_capture_lines(const model::Soc& soc) {
    return soc.stats.counter("capture_L.lost_lines") + soc.stats.counter("capture_R.lost_lines");
}

// stats.json's "drops": what the run lost, by kind.
Json drops_document(const model::Soc& soc) {
    const auto count = [&](const std::string& key) { return soc.stats.counter(key); };
    return {{"camera_frames_no_bank", count("frames_dropped_no_bank")},
            {"camera_frames_overwritten", count("frames_overwritten")},
            {"camera_frames_overflow", count("frames_dropped_overflow")},
            {"capture_lost_lines", lost_capture_lines(soc)},
            {"records", count("records_dropped")},
            {"results", count("dma.results_dropped")}};
}

// stats.json's "trace" (--vcd): the window written and the tracer's own figures.
Json trace_document(const Run& run, const RunEnd& end) {
    const model::Tracer::Figures& trace = run.tracer().figures();
    const model::Stats& stats = run.soc().stats;
    return {{"start_cycle", end.trace_reached ? Json(stats.cycles(trace.start_ps))
                                              : Json()},  // the run stopped before the window
            {"end_cycle", trace.end_ps == model::Tracer::kNever
                              ? Json()  // no end: every change recorded
                              : Json(stats.cycles(trace.end_ps))},
            {"changes", trace.changes_written},
            {"late_changes", trace.late_changes},
            {"peak_buffered_changes", trace.peak_buffered}};
}

// stats.json's "simulator": how fast the host ran the model.
Json simulator_document(const RunSpec& spec, const Run& run, const RunEnd& end,
                        std::uint64_t cycles) {
    const model::Soc& soc = run.soc();
    const double wall = end.wall_seconds;
    return {{"wall_seconds", wall},
            {"simulated_cycles_per_second", wall > 0 ? cycles / wall : 0.0},
            {"frames_per_wall_second", wall > 0 ? soc.stats.frames_done() / wall : 0.0},
            // The simulation thread's own CPU time: below the wall time by what it waited for
            // the workers (or was kept from its core).
            {"simulation_thread_cpu_seconds", end.simulation_thread_cpu_seconds},
            {"worker_cpu_seconds", soc.worker_cpu_seconds()},
            {"threads", spec.threads},
            {"extractor_rows_from_workers", soc.rows_expected_share()}};
}

// The summary's DDR line: the utilisation and, with the DDR3 device, its bus, row hits,
// refresh and busiest port.
std::string ddr_summary(const RunSpec& spec, const Json& ddr) {
    std::string line = std::to_string(100.0 * ddr["utilisation"].get<double>());
    line = line.substr(0, line.find('.') + 2) + " % (" + spec.configuration.ddr.model;
    if (ddr.contains("device")) {
        const Json& device = ddr["device"];
        std::string busiest;
        double most = -1;
        for (const auto& [port, port_figures] : ddr["ports"].items()) {
            for (const char* channel : {"read", "write"}) {
                const double utilisation =
                    port_figures[std::string(channel) + "_channel_utilisation"].get<double>();
                if (utilisation > most) {
                    most = utilisation;
                    busiest = port + " " + channel;
                }
            }
        }
        char text[200];
        std::snprintf(text, sizeof text,
                      ": data bus %.1f %%, row hits %.1f %%, refresh %.1f %%; busiest port %s "
                      "%.1f %%",
                      100 * device["data_bus_utilisation"].get<double>(),
                      100 * device["row_hit_rate"].get<double>(),
                      100 * device["refresh_share"].get<double>(), busiest.c_str(), 100 * most);
        line += text;
    }
    return line;
}

// The summary's first lines: the status, what was lost, the mode, the input and the frames.
void print_outcome(const RunSpec& spec, const Run& run, const RunFigures& figures) {
    const model::Soc& soc = run.soc();
    const auto count = [&](const std::string& key) {
        return static_cast<unsigned long long>(soc.stats.counter(key));
    };
    std::printf("%-28s %s\n", "status", (soc.status + ": " + soc.reason).c_str());
    std::string lost_line;
    for (const model::Soc::Loss& loss : soc.losses())
        lost_line += (lost_line.empty() ? "" : ", ") + loss.what;
    std::printf("%-28s %s\n", "lost", lost_line.empty() ? "nothing" : lost_line.c_str());
    std::printf("%-28s %s, %s cameras\n", "mode", spec.configuration.mode.c_str(),
                spec.configuration.camera.mode.c_str());
    std::printf("%-28s %s%s\n", "input", run.source().describe().c_str(),
                figures.cut_short.empty() ? "" : "  (CUT SHORT: see the warning)");
    std::printf("%-28s %d processed, %d in flight at the end\n", "frames", soc.stats.frames_done(),
                static_cast<int>(soc.stats.frames().size()) - soc.stats.frames_done());
    std::printf(
        "%-28s %llu camera frames without a free bank, %llu overwritten, %llu lost "
        "to a capture overflow (%llu lines)\n",
        "dropped frames", count("frames_dropped_no_bank"), count("frames_overwritten"),
        count("frames_dropped_overflow"), static_cast<unsigned long long>(lost_capture_lines(soc)));
    std::printf("%-28s %llu records (full multi-buffer section), %llu results (result ring)\n",
                "dropped data", count("records_dropped"), count("dma.results_dropped"));
}

// The summary's figures: fps, bottleneck, steady state, latency, DDR, resources, speed.
void print_figures(const RunSpec& spec, const Run& run, const RunFigures& figures) {
    const model::Performance& performance = figures.performance;
    std::printf("%-28s %.3f (at %s; results leave at %.3f)\n", "fps", performance.fps,
                performance.measured_at.empty() ? "-" : performance.measured_at.c_str(),
                performance.exit_fps);
    std::printf("%-28s %s\n", "bottleneck",
                performance.bottleneck.empty() ? "-" : performance.bottleneck.c_str());
    std::string steady = performance.steady_state ? "yes" : "no";
    for (const std::string& reason : performance.not_steady) steady += "; " + reason;
    std::printf("%-28s %s\n", "steady state", steady.c_str());
    std::printf("%-28s %.1f\n", "frame period [cycles]", performance.frame_period_cycles);
    const Json& latency = figures.stats["latency_cycles"];
    if (latency.contains("p50")) {
        std::printf("%-28s %.0f / %.0f / %.0f / %.0f\n", "latency p50/p95/p99/max [cyc]",
                    latency["p50"].get<double>(), latency["p95"].get<double>(),
                    latency["p99"].get<double>(), latency["max"].get<double>());
    }
    std::printf("%-28s %s)\n", "DDR busy", ddr_summary(spec, figures.stats["ddr"]).c_str());
    const model::Resources& used = figures.used;
    const model::Device& device = figures.device;
    std::printf(
        "%-28s %.0f LUT + %.0f LUTRAM (%.1f %%), %.0f FF, %.1f BRAM36 (%.1f %%), "
        "%.0f DSP of the %s%s\n",
        "FPGA resources", used.lut, used.lutram,
        100 * (used.lut + used.lutram) / device.capacity.lut, used.ff, used.bram,
        100 * used.bram / device.capacity.bram, used.dsp, device.part.c_str(),
        figures.exceeded.empty() ? "" : "  DOES NOT FIT");
    std::printf("%-28s %zu\n", "matches sent", run.results().matches());
    const double wall = figures.wall_seconds;
    std::printf("%-28s %.2f s wall, %.2f frames/s, %.3g cycles/s\n", "simulator", wall,
                run.soc().stats.frames_done() / wall, figures.cycles / wall);
}

}  // namespace

RunFigures gather_figures(const RunSpec& spec, const Run& run, const RunEnd& end) {
    const model::Soc& soc = run.soc();
    RunFigures figures;
    figures.wall_seconds = end.wall_seconds;
    const sc_core::sc_time end_time = sc_core::sc_time_stamp();
    figures.cycles = soc.stats.cycles(end_time);
    figures.performance = soc.performance();
    Json& stats = figures.stats;
    stats["status"] = soc.status;
    stats["reason"] = soc.reason;
    stats["mode"] = spec.configuration.mode;
    const Json stage_figures = model::stats_json(soc.stats, figures.performance, end_time);
    for (const auto& [key, value] : stage_figures.items()) stats[key] = value;
    stats["ddr"] = soc.ddr_figures(end_time);
    stats["rectifier_map"] = soc.rectifier->map_figures();
    const std::vector<model::BlockCost> cost = model::estimate_resources(spec.configuration);
    figures.used = model::total(cost);
    figures.device = model::xc7z045();
    figures.exceeded = model::exceeded(figures.used, figures.device);
    stats["resources"] = resources_document(cost, figures, spec.configuration);
    stats["frames_processed"] = soc.stats.frames_done();
    stats["frames_in_flight"] =
        static_cast<int>(soc.stats.frames().size()) - soc.stats.frames_done();
    stats["drops"] = drops_document(soc);
    stats["matches"] = run.results().matches();
    if (run.accuracy()) stats["accuracy"] = run.accuracy()->json();
    if (spec.vcd.enabled) stats["trace"] = trace_document(run, end);
    if (const Json cosim = soc.feature_extractor->cosim_json(); !cosim.is_null())
        stats["cosim"]["feature_extractor"] = cosim;
    if (const model::CosimComparison* cosim = soc.match_executor->cosim())
        stats["cosim"]["match_executor"] = cosim->json();
    stats["input"] = run.source().describe();
    // An input cut short (a truncated video) plays up to the cut and says so.
    figures.cut_short = run.source().cut_short();
    stats["inputs"] = {{"truncated", figures.cut_short.size()},
                       {"truncated_inputs", figures.cut_short}};
    stats["simulator"] = simulator_document(spec, run, end, figures.cycles);
    stats["config"] = Json::parse(spec.parameters.to_json(0));
    return figures;
}

std::string write_output_set(const RunSpec& spec, Run& run, const RunFigures& figures,
                             const std::string& command) {
    try {
        OutputSet& output = run.output();
        {
            // The per-frame records and the DDR timeline are written one by one (a long run's
            // would otherwise be built as one JSON value at the end).
            std::ofstream file(output.file("stats.json"), std::ios::binary | std::ios::trunc);
            std::string head = figures.stats.dump(2);
            head.erase(head.size() - 2);  // "\n}"
            file << head << ",\n  ";
            model::write_frames_json(file, run.soc().stats);
            file << "\n}\n";
            file.close();
            if (!file) return write_error(spec.output_folder + "/stats.json", errno ? errno : EIO);
        }
        // What each figure of stats.json is (--list-stats).
        model::FigureRegistry described;
        model::register_figures(described, spec.configuration);
        output.write("stats_schema.json", described.schema().dump(2) + "\n");
        output.write("config.cfg", "# The effective parameters of: " + command +
                                       "\n# Repeat the run with --config this file (and the same "
                                       "inputs and --frames).\n" +
                                       spec.parameters.to_config());
        // The baseline is written whole before the folder is replaced, and takes its name
        // after: a baseline that cannot be written fails the run (exit 2) with --out and the
        // earlier baseline as they were.
        const BaselineOptions& wanted = spec.baseline;
        std::optional<PendingFile> new_baseline;
        if (!wanted.write_path.empty()) {
            new_baseline.emplace(
                wanted.write_path,
                baseline::make(baseline::Json::parse(figures.stats.dump()), command,
                               wanted.figure_patterns, wanted.tolerance_specs)
                        .dump(2) +
                    "\n");
            if (!new_baseline->error().empty()) return new_baseline->error();
        }
        output.commit();
        // The DDR trace, like the baseline, takes its names once the folder is in place.
        if (DdrTraceFiles* trace = run.ddr_trace())
            if (std::string error = trace->publish(); !error.empty()) return error;
        return new_baseline ? new_baseline->publish() : "";
    } catch (const std::exception& e) {
        return e.what();
    }
}

void print_summary(const RunSpec& spec, const Run& run, const RunFigures& figures) {
    print_outcome(spec, run, figures);
    print_figures(spec, run, figures);
    std::printf("%-28s %s\n", "output", spec.output_folder.c_str());
    if (!spec.baseline.write_path.empty())
        std::printf("%-28s %s\n", "baseline written", spec.baseline.write_path.c_str());
    if (spec.vcd.enabled) {
        const model::Tracer::Figures& trace = run.tracer().figures();
        std::printf(
            "%-28s %s/trace.vcd: %zu changes%s\n", "trace", spec.output_folder.c_str(),
            trace.changes_written,
            trace.late_changes ? " (SOME CHANGES ARRIVED TOO LATE: see stats.json trace)" : "");
    }
    if (const DdrTraceFiles* trace = run.ddr_trace()) {
        std::printf("%-28s %s: %llu transactions (requests also in %s)\n", "ddr trace",
                    trace->path().c_str(), static_cast<unsigned long long>(trace->transactions()),
                    trace->stl().c_str());
    }
    std::fflush(stdout);
    for (const std::string& line : figures.cut_short)
        std::fprintf(stderr, "%s: warning: %s; the run used the frames before the cut\n",
                     kProgramName, line.c_str());
}

bool within_baseline(const RunSpec& spec, const RunFigures& figures) {
    const std::string& path = spec.baseline.compare_path;
    if (path.empty()) return true;
    const auto rows =
        baseline::compare(spec.baseline.stored, baseline::Json::parse(figures.stats.dump()));
    if (!baseline::passed(rows)) {
        std::printf("baseline %s: figures moved\n%s", path.c_str(), baseline::table(rows).c_str());
        std::fprintf(stderr, "%s: figures moved outside the tolerance of baseline %s\n",
                     kProgramName, path.c_str());
        return false;
    }
    std::printf("%-28s %s: every figure within its tolerance\n", "baseline", path.c_str());
    return true;
}

}  // namespace binofeat::sim
