// binofeat-explore: architecture-exploration sweeps. A base configuration plus axes
// (--sweep key=v1,v2,... or key=a:b:+s / a:b:xf ranges, or a sweep file) make a grid of design
// points; every point is one binofeat-sim run in DIR/points/<name>/, run by an existing engine
// (local processes, GNU parallel over ssh logins, or a Slurm job array); the figures of every
// point are gathered into DIR/results.csv and DIR/results.json, and tools/report.py draws
// DIR/index.html. Everything is checked before the first point runs (every value of every axis,
// the grid's size, --out, the engine); a point that already has its results is not run again
// (resumable); a point that failed or could not keep up is a row with its status. SIGINT,
// SIGTERM and SIGHUP stop a sweep: no new point starts, the running ones are told to stop
// (explore_run.hpp), the results are written. docs/explore.md.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"
#include "explore_results.hpp"
#include "explore_run.hpp"

namespace {

using namespace binofeat::explore;

constexpr int kExitPointsFailed = 5;
constexpr std::size_t kDefaultMaxPoints = 10000;
constexpr const char* kMarker = ".binofeat-explore";  // marks DIR as a sweep of ours

const char* kUsage =
    "usage: binofeat-explore --sweep key=VALUES... [options]\n"
    "Runs a grid of design points, one binofeat-sim run each, gathers their figures into\n"
    "DIR/results.csv, DIR/results.json and DIR/index.html, and answers --goal/--minimize.\n"
    "The grid:\n"
    "  --sweep key=VALUES      an axis: v1,v2,... or a range a:b:+step (add) or a:b:xfactor\n"
    "                          (multiply), b included; several make a grid, the last fastest\n"
    "  --sweep-file FILE       axes, one a line in the config format: key = v1, v2 (or a range)\n"
    "  --max-points N          refuse a range or a grid of more than N points (default 10000)\n"
    "What every point runs:\n"
    "  --config FILE           the base configuration, as for binofeat-sim\n"
    "  --set key=value         a base parameter (repeatable; a later one replaces an earlier)\n"
    "  --frames N|auto         binofeat-sim's --frames (default: binofeat-sim's)\n"
    "  --sim-args \"...\"        more binofeat-sim options (shell words), e.g. the inputs\n"
    "  --accuracy              score every point's matches (binofeat-sim --accuracy)\n"
    "  --sim PATH              the simulator (default: the binofeat-sim beside this program)\n"
    "The question:\n"
    "  --goal FIGURE OP NUMBER a goal (repeatable): OP one of >= <= > < == (== within 1e-9\n"
    "                          relative), FIGURE a numeric column of results.csv, e.g.\n"
    "                          'fps>=162', 'latency_cycles.p99<=2000000', 'drops.records==0'\n"
    "  --minimize FIGURE       among the points whose status is ok and that meet every goal,\n"
    "                          the answer is the one with the least FIGURE (ties, and without\n"
    "                          --minimize: the first in grid order); printed as 'answer: ...'\n"
    "                          and kept in results.json's \"answer\"\n"
    "Where and how:\n"
    "  --out DIR               the sweep's folder (default explore): new, empty or a sweep\n"
    "  --engine local|parallel|slurm\n"
    "                          local processes (default), GNU parallel on ssh logins, or one\n"
    "                          Slurm array task per point (the paths shared by every machine)\n"
    "  --jobs N                points at once (local), per login (parallel); default: the cores\n"
    "                          (each point gets binofeat-sim --threads cores/N, 1 to 256)\n"
    "  --sshloginfile FILE     --engine parallel: one [cores/]sshlogin a line\n"
    "  --slurm-args \"...\"      --engine slurm: more sbatch options (partition, time limit)\n"
    "  --no-report             do not draw DIR/index.html\n"
    "  --reports               also draw every point's run report (points/NAME/report.html,\n"
    "                          linked from the page's table; about 1.5 s a point)\n"
    "  --help, -h              this text\n"
    "Everything (every value of every axis, the figures of --goal and --minimize, DIR, the\n"
    "engine) is checked before anything runs or is made; one frame of the first point runs in a\n"
    "temporary folder for it. Resuming (the same DIR again) runs only the points not done: a\n"
    "point is done when it finished and its point.json (every effective parameter, --frames,\n"
    "--sim-args, the input files' sizes and times, the simulator's hash) equals what would run\n"
    "now; the others run again and the console says why.\n"
    "SIGINT, SIGTERM, SIGHUP: no new point starts, the running ones stop at a frame boundary\n"
    "(through GNU parallel they finish), the results are written; a second signal: the points\n"
    "stop at once and nothing is gathered. An interrupted point runs again on resume.\n"
    "Exit status: 0 every point ran (ok, degraded, unsustainable, ...; with or without an\n"
    "answer), 2 bad input (nothing run or written) or a result file that cannot be written,\n"
    "5 a point failed (no stats.json, or binofeat-sim exited 2), was interrupted or did not\n"
    "run, 130/143/129 stopped by SIGINT/SIGTERM/SIGHUP.\n";

// binofeat-sim's --threads for each point, so that the points running at once do not
// oversubscribe the cores of the machine they run on: its cores / the points at once, from 1 to
// binofeat-sim's 256 (it runs that many workers beside its simulation thread; 1 is no second
// thread). For
// GNU parallel and Slurm the command counts the cores where it runs (nproc; a Slurm task sees
// its allocation); a Slurm task is one point. docs/explore.md, "Engines".
std::string point_threads(const std::string& engine, int jobs) {
    if (engine == "local")
        return std::to_string(
            std::clamp(static_cast<int>(std::thread::hardware_concurrency()) / jobs, 1, 256));
    const std::string per = engine == "slurm" ? "1" : std::to_string(jobs);
    return "\"$(t=$(($(nproc) / " + per + ")); echo $((t < 1 ? 1 : t > 256 ? 256 : t)))\"";
}

struct Axis {
    std::string key;
    std::vector<std::string> values;
};

// "1,2,4" or "1:16:x2" or "0.5:2:+0.5"; a range is counted before it is made, and refused if
// it has more than `max_values` values.
std::vector<std::string> expand(const std::string& key, const std::string& spec,
                                std::size_t max_values) {
    std::vector<std::string> out;
    const auto c1 = spec.find(':');
    if (c1 != std::string::npos && spec.find(',') == std::string::npos) {
        const auto c2 = spec.find(':', c1 + 1);
        if (c2 == std::string::npos)
            throw std::runtime_error("--sweep " + key + ": a range is a:b:+step or a:b:xfactor");
        const std::string step = spec.substr(c2 + 1);
        double a = 0, b = 0, s = 0;
        if (step.size() < 2 || (step[0] != '+' && step[0] != 'x'))
            throw std::runtime_error("--sweep " + key + ": the step is +s or xf, got '" + step +
                                     "'");
        const bool add = step[0] == '+';
        if (!parse_number(spec.substr(0, c1), a) ||
            !parse_number(spec.substr(c1 + 1, c2 - c1 - 1), b) ||
            !parse_number(step.substr(1), s) || !(s > 0) || (!add && !(s > 1)) || !(a <= b) ||
            (!add && !(a > 0)))
            throw std::runtime_error(
                "--sweep " + key + ": bad range '" + spec + "'" +
                (!add && !(a > 0) ? " (a multiplying range starts above 0)" : ""));
        const double count =
            1 + std::floor((add ? (b - a) / s : std::log(b / a) / std::log(s)) + 1e-9);
        if (!(count <= static_cast<double>(max_values)))
            throw std::runtime_error("--sweep " + key + ": the range '" + spec + "' has " +
                                     number_text(count) + " values, more than --max-points " +
                                     std::to_string(max_values));
        for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i)
            out.push_back(number_text(add ? a + static_cast<double>(i) * s
                                          : a * std::pow(s, static_cast<double>(i))));
        return out;
    }
    std::stringstream ss(spec);
    for (std::string v; std::getline(ss, v, ',');) {
        v = trim(v);
        if (v.empty())
            throw std::runtime_error("--sweep " + key + ": an empty value in '" + spec + "'");
        if (std::find(out.begin(), out.end(), v) != out.end())
            throw std::runtime_error("--sweep " + key + ": the value '" + v +
                                     "' is given twice (two points would run the same design)");
        out.push_back(v);
    }
    if (out.empty()) throw std::runtime_error("--sweep " + key + " has no values");
    return out;
}

Axis parse_axis(const std::string& text, std::size_t max_values) {
    const auto eq = text.find('=');
    if (eq == std::string::npos)
        throw std::runtime_error("--sweep expects key=values, got '" + text + "'");
    Axis a{trim(text.substr(0, eq)), {}};
    a.values = expand(a.key, trim(text.substr(eq + 1)), max_values);
    return a;
}

// The folder a path is in ("." for a bare name).
std::string parent_of(std::string p) {
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    const auto slash = p.rfind('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : p.substr(0, slash);
}

// --out: a new folder in an existing one, an empty folder, or a sweep of ours (its marker, or
// the points/ and results.json of a sweep made before the marker).
void check_out(const std::string& out) {
    if (is_folder(out)) {
        if (!exists(out + "/" + kMarker) &&
            !(is_folder(out + "/points") && exists(out + "/results.json"))) {
            if (!is_empty_folder(out))
                throw std::runtime_error("--out '" + out +
                                         "' is a folder that is neither empty nor a sweep "
                                         "(no " +
                                         kMarker + " in it); choose another --out");
        }
    } else if (exists(out)) {
        throw std::runtime_error("--out '" + out + "' is a file, not a folder");
    } else if (!is_folder(parent_of(out))) {
        throw std::runtime_error("the folder of --out '" + out + "' ('" + parent_of(out) +
                                 "') does not exist");
    }
    if (access(is_folder(out) ? out.c_str() : parent_of(out).c_str(), W_OK) != 0)
        throw std::runtime_error("cannot write in '" + (is_folder(out) ? out : parent_of(out)) +
                                 "': " + std::strerror(errno));
}

// Every distinct value of every axis at once, with the base configuration, --frames and
// --sim-args: binofeat-sim --list-params reads them all (a later --set replaces an earlier one,
// each is checked as it is read) and says the first it refuses.
void check_values(const std::string& sim, const std::vector<std::string>& base,
                  const std::vector<Axis>& axes, const std::string& frames,
                  const std::string& sim_args) {
    std::vector<std::string> check = {"/bin/sh", "-c", "exec \"$0\" \"$@\" " + sim_args, sim,
                                      "--list-params"};
    check.insert(check.end(), base.begin(), base.end());
    for (const Axis& a : axes) {
        std::set<std::string> seen;
        for (const std::string& v : a.values)
            if (seen.insert(v).second) check.insert(check.end(), {"--set", a.key + "=" + v});
    }
    if (!frames.empty()) check.insert(check.end(), {"--frames", frames});
    std::string output;
    if (run(check, output) != 0) {
        std::string line = output.substr(0, output.find('\n'));
        std::stringstream ss(output);
        for (std::string l; std::getline(ss, l);)
            if (l.find("error: ") != std::string::npos) {
                line = l.substr(l.find("error: ") + 7);
                break;
            }
        throw std::runtime_error(trim(line).empty() ? "binofeat-sim refused the parameters"
                                                    : trim(line));
    }
}

// The engine's programs, and for Slurm a controller that answers.
void check_engine(const std::string& engine) {
    if (engine == "parallel" && in_path("parallel").empty())
        throw std::runtime_error(
            "--engine parallel: GNU parallel is not installed (no 'parallel' in PATH)");
    if (engine == "slurm") {
        for (const char* tool : {"sbatch", "scancel", "scontrol"})
            if (in_path(tool).empty())
                throw std::runtime_error(std::string("--engine slurm: no '") + tool +
                                         "' in PATH (is Slurm installed?)");
        std::string output;
        const int rc = run({"scontrol", "ping"}, output);
        if (rc != 0 || output.find("is UP") == std::string::npos) {
            // The line that says it ("... is DOWN", "fatal: ..."), else the first one.
            std::string why = trim(output.substr(0, output.find('\n')));
            std::stringstream lines(output);
            for (std::string l; std::getline(lines, l);)
                if (l.find("is DOWN") != l.npos || l.find("fatal:") != l.npos) why = trim(l);
            throw std::runtime_error(
                "--engine slurm: the Slurm controller does not answer "
                "(scontrol ping: " +
                (why.empty() ? "exit " + std::to_string(rc) : why) + ")");
        }
    }
}

// One frame of the first point in a temporary folder (removed after): its stats.json has every
// effective parameter and every figure the points' rows will have, before anything is made.
Json probe(const std::string& sim, const std::vector<std::string>& base, const Point& first,
           const std::string& sim_args) {
    const char* tmpdir = std::getenv("TMPDIR");
    std::string folder =
        std::string(tmpdir && *tmpdir ? tmpdir : "/tmp") + "/binofeat-explore-probe.XXXXXX";
    if (mkdtemp(folder.data()) == nullptr)
        throw std::runtime_error("cannot make a temporary folder in '" + parent_of(folder) +
                                 "': " + std::strerror(errno));
    std::vector<std::string> command = {
        "/bin/sh", "-c",           "exec \"$0\" \"$@\" " + sim_args, sim, "--quiet",
        "--out",   folder + "/run"};
    command.insert(command.end(), base.begin(), base.end());
    for (const auto& [k, v] : first.set) command.insert(command.end(), {"--set", k + "=" + v});
    command.insert(command.end(), {"--frames", "1"});
    std::string output;
    Json stats;
    try {
        run(command, output);
        stats = Json::parse(slurp(folder + "/run/stats.json"));
    } catch (const std::exception&) {
        stats = Json();
    }
    std::error_code ignored;
    std::filesystem::remove_all(folder, ignored);
    if (!stats.is_object()) {
        std::string line = trim(output.substr(0, output.find('\n')));
        std::stringstream lines(output);
        for (std::string l; std::getline(lines, l);)
            if (l.find("error: ") != std::string::npos) {
                line = trim(l.substr(l.find("error: ") + 7));
                break;
            }
        throw std::runtime_error("one frame of the first point (" + first.name +
                                 ") gave no stats.json" + (line.empty() ? "" : ": " + line));
    }
    return stats;
}

// Every figure of --goal and --minimize is a numeric column the rows will have: the standard
// figures, the probe's, a swept axis of numbers.
void check_question(const Question& q, const std::vector<Axis>& axes, const Json& stats) {
    std::vector<std::string> known = standard_figures(),
                             text = {"point",  "exit_code",  "status",
                                     "reason", "bottleneck", "steady_state"};
    const Json figures = figures_of(stats);
    for (const auto& [k, v] : figures.items()) {
        if (std::find(text.begin(), text.end(), k) != text.end()) continue;
        if (v.is_number() || v.is_null())
            known.push_back(k);
        else
            text.push_back(k);
    }
    for (const Axis& a : axes) {
        double d = 0;
        const bool numbers = std::all_of(a.values.begin(), a.values.end(),
                                         [&](const std::string& v) { return parse_number(v, d); });
        (numbers ? known : text).push_back(a.key);
    }
    std::vector<std::pair<std::string, std::string>> named;
    for (const Goal& g : q.goals) named.emplace_back(g.figure, "--goal '" + g.text + "'");
    if (!q.minimize.empty()) named.emplace_back(q.minimize, "--minimize " + q.minimize);
    for (const auto& [figure, option] : named) {
        if (std::find(text.begin(), text.end(), figure) != text.end())
            throw std::runtime_error(option + ": '" + figure + "' is not a number");
        check_figure(figure, option, known);
    }
}

}  // namespace

int main(int argc, char** argv) {
    const char* prog = "binofeat-explore";
    try {
        watch_stop_signals();
    } catch (const std::exception& e) {
        return binofeat::cli::fail(prog, e.what());
    }
    try {
        std::vector<std::string> base;                           // --config / --set, passed on
        std::vector<std::pair<std::string, std::string>> specs;  // axis text, where it came from
        std::vector<Axis> axes;
        std::string out = "explore", engine = "local", sshlogins, sim_args, frames, slurm_args;
        std::size_t max_points = kDefaultMaxPoints;
        Question question;
        // The simulator beside this program (found through /proc, so a call through PATH works).
        std::string self = absolute_path("/proc/self/exe");
        if (self == "/proc/self/exe") self = absolute_path(argv[0]);
        std::string sim = self.substr(0, self.rfind('/') + 1) + "binofeat-sim";
        int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        bool report = true, point_reports = false;
        binofeat::cli::Args args(argc, argv);
        while (!args.done()) {
            const std::string opt = args.next_option();
            if (opt == "--config") {
                const std::string f = args.value(opt);
                if (!is_file(f)) throw std::runtime_error("cannot read config file '" + f + "'");
                base.insert(base.end(), {"--config", absolute_path(f)});
            } else if (opt == "--set") {
                base.insert(base.end(), {"--set", args.value(opt)});
            } else if (opt == "--sweep") {
                specs.emplace_back(args.value(opt), "");
            } else if (opt == "--sweep-file") {
                const std::string f = args.value(opt);
                if (is_folder(f))
                    throw std::runtime_error("--sweep-file '" + f + "' is a folder, not a file");
                std::ifstream in(f);
                if (!in) throw std::runtime_error("cannot read sweep file '" + f + "'");
                int n = 0;
                for (std::string line; std::getline(in, line);) {
                    ++n;
                    const auto hash = line.find('#');
                    if (hash != std::string::npos) line.resize(hash);
                    line = trim(line);
                    if (!line.empty()) specs.emplace_back(line, f + ":" + std::to_string(n) + ": ");
                }
                if (in.bad()) throw std::runtime_error("cannot read sweep file '" + f + "'");
            } else if (opt == "--max-points") {
                const std::string v = args.value(opt);
                if (v.empty() || v.size() > 9 || v.find_first_not_of("0123456789") != v.npos ||
                    std::stoul(v) < 1)
                    throw std::runtime_error("--max-points needs a whole number >= 1, got '" + v +
                                             "'");
                max_points = std::stoul(v);
            } else if (opt == "--frames") {
                frames = args.value(opt);
            } else if (opt == "--sim-args") {
                sim_args = args.value(opt);
            } else if (opt == "--out") {
                out = args.value(opt);
            } else if (opt == "--engine") {
                engine = args.value(opt);
                if (engine != "local" && engine != "parallel" && engine != "slurm")
                    throw std::runtime_error("--engine is local, parallel or slurm, got '" +
                                             engine + "'");
            } else if (opt == "--jobs") {
                const std::string v = args.value(opt);
                double n = 0;
                if (!parse_number(v, n) || n < 1 || n > 4096 || n != std::floor(n))
                    throw std::runtime_error("--jobs needs a whole number from 1 to 4096, got '" +
                                             v + "'");
                jobs = static_cast<int>(n);
            } else if (opt == "--sshloginfile") {
                sshlogins = args.value(opt);
                if (!is_file(sshlogins))
                    throw std::runtime_error("cannot read ssh login file '" + sshlogins + "'");
            } else if (opt == "--slurm-args") {
                slurm_args = args.value(opt);
            } else if (opt == "--sim") {
                sim = absolute_path(args.value(opt));
            } else if (opt == "--accuracy") {
                sim_args += " --accuracy";
            } else if (opt == "--goal") {
                question.goals.push_back(parse_goal(args.value(opt)));
            } else if (opt == "--minimize") {
                const std::string figure = trim(args.value(opt));
                if (!question.minimize.empty())
                    throw std::runtime_error("--minimize is given twice ('" + question.minimize +
                                             "', '" + figure + "')");
                if (figure.empty()) throw std::runtime_error("--minimize needs a figure");
                question.minimize = figure;
            } else if (opt == "--no-report") {
                report = false;
            } else if (opt == "--reports") {
                point_reports = true;
            } else if (opt == "--help" || opt == "-h") {
                std::cout << kUsage;
                return 0;
            } else {
                throw std::runtime_error("unknown option '" + opt + "' (see --help)");
            }
        }
        // The axes and the grid's size.
        for (const auto& [text, where] : specs) {
            try {
                axes.push_back(parse_axis(text, max_points));
            } catch (const std::exception& e) {
                throw std::runtime_error(where + e.what());
            }
        }
        if (axes.empty()) throw std::runtime_error("no --sweep axis (see --help)");
        for (std::size_t i = 0; i < axes.size(); ++i)
            for (std::size_t j = 0; j < i; ++j)
                if (axes[i].key == axes[j].key)
                    throw std::runtime_error("axis '" + axes[i].key + "' is swept twice");
        double grid = 1;
        std::string shape;
        for (const Axis& a : axes) {
            grid *= static_cast<double>(a.values.size());
            shape += (shape.empty() ? "" : " x ") + std::to_string(a.values.size());
        }
        if (grid > static_cast<double>(max_points))
            throw std::runtime_error("the grid has " + number_text(grid) + " points (" + shape +
                                     "), more than --max-points " + std::to_string(max_points));
        if (engine == "parallel" && sshlogins.empty())
            throw std::runtime_error("--engine parallel needs --sshloginfile FILE");
        if (!is_file(sim) || access(sim.c_str(), X_OK) != 0)
            throw std::runtime_error("no simulator at '" + sim + "' (use --sim)");
        // The grid.
        std::vector<Point> points;
        const std::size_t total = static_cast<std::size_t>(grid);
        for (std::size_t i = 0; i < total; ++i) {
            Point p;
            std::vector<std::size_t> idx(axes.size());
            std::size_t rest = i;  // the last axis varies fastest
            for (std::size_t a = axes.size(); a-- > 0;) {
                idx[a] = rest % axes[a].values.size();
                rest /= axes[a].values.size();
            }
            for (std::size_t a = 0; a < axes.size(); ++a)
                p.set.emplace_back(axes[a].key, axes[a].values[idx[a]]);
            p.name = point_name(i, p.set);
            points.push_back(p);
        }
        // Everything is checked before anything is made: the axes and the grid's size, then
        // --out, every value of every axis (one binofeat-sim --list-params), the engine, then
        // one frame of the first point for the effective parameters and the figures.
        check_out(out);
        check_values(sim, base, axes, frames, sim_args);
        check_engine(engine);
        const Json stats = probe(sim, base, points.front(), sim_args);
        check_question(question, axes, stats);
        const Setup setup = setup_of(sim, stats, frames, sim_args);
        if (stop_signal() != 0) return 128 + stop_signal();
        // The sweep's folder, marked as one.
        if (!is_folder(out) && mkdir(out.c_str(), 0777) != 0)
            throw std::runtime_error("cannot create '" + out + "': " + std::strerror(errno));
        const std::string abs_out = absolute_path(out);
        if (!exists(abs_out + "/" + kMarker))
            write_atomically(abs_out + "/" + kMarker,
                             "A binofeat-explore sweep: points/<name>/ holds each design point, "
                             "results.csv and results.json gather them (docs/explore.md).\n");
        if (!is_folder(abs_out + "/points") && mkdir((abs_out + "/points").c_str(), 0777) != 0)
            throw std::runtime_error("cannot create '" + abs_out +
                                     "/points': " + std::strerror(errno));
        for (Point& p : points) {
            p.dir = abs_out + "/points/" + p.name;
            p.key = point_key(setup, p);
            // Sanitizer options reach the points on other machines too (ssh does not pass the
            // environment on).
            std::string cmd;
            for (const char* var : {"ASAN_OPTIONS", "UBSAN_OPTIONS", "LSAN_OPTIONS"})
                if (const char* v = std::getenv(var))
                    cmd += std::string(var) + "=" + quote(v) + " ";
            cmd += quote(sim) + " --quiet --out " + quote(p.dir);
            for (const std::string& b : base) cmd += " " + quote(b);
            for (const auto& [k, v] : p.set) cmd += " --set " + quote(k + "=" + v);
            if (!frames.empty()) cmd += " --frames " + quote(frames);
            cmd += " --threads " + point_threads(engine, jobs);
            if (!sim_args.empty()) cmd += " " + sim_args;  // a --threads there wins
            // A point starts in an empty folder with its key (point.json); the exit code marks
            // it done; its stderr is kept beside its results. The shell traps the stop signals,
            // so it outlives them: it waits for binofeat-sim (which stops at a frame boundary,
            // 130/143/129) and records its exit code.
            const std::string code = quote(p.dir + "/exit_code");
            const std::string key = quote(p.dir + "/point.json");
            p.command = "trap : INT TERM HUP; rm -rf " + quote(p.dir) + " && mkdir -p " +
                        quote(p.dir) + " && printf '%s\\n' " + quote(p.key) + " >" + key +
                        ".tmp && mv -f " + key + ".tmp " + key + " && " + cmd + " >" +
                        quote(p.dir + "/summary.txt") + " 2>" + quote(p.dir + "/stderr.txt") +
                        "; echo $? >" + code + ".tmp && mv -f " + code + ".tmp " + code;
        }
        std::vector<std::string> todo, reasons;
        for (const Point& p : points) {
            if (done(p)) continue;
            todo.push_back(p.command);
            if (!is_folder(p.dir)) continue;  // new
            const std::string change = key_change(p);
            reasons.push_back(change.empty() ? "interrupted" : change);
        }
        const std::size_t skipped = points.size() - todo.size();
        if (!reasons.empty())
            std::fprintf(stderr, "binofeat-explore: %s\n", rerun_line(reasons).c_str());
        std::fprintf(stderr,
                     "binofeat-explore: %zu points, %zu already done, %zu to run (%s engine)\n",
                     points.size(), skipped, todo.size(), engine.c_str());
        if (!todo.empty()) {
            const std::string list = abs_out + "/commands.txt";
            std::string commands;
            for (const std::string& command : todo) commands += command + "\n";
            write_atomically(list, commands);
            if (engine == "local") {
                run_local(todo, jobs, skipped);
            } else if (engine == "parallel") {
                // GNU parallel runs the commands on the ssh logins (the paths must be the same
                // there: a shared folder); --joblog keeps what ran where.
                run_parallel(list, jobs, absolute_path(sshlogins), abs_out + "/parallel.log");
            } else {
                const std::string script = abs_out + "/slurm_job.sh";
                std::ostringstream sh;
                sh << "#!/bin/bash\n#SBATCH --job-name=binofeat-explore\n#SBATCH --output="
                   << abs_out << "/points/slurm-%A_%a.log\n"
                   << "line=$((SLURM_ARRAY_TASK_ID + 1))\n"
                   << "eval \"$(sed -n \"${line}p\" " << quote(list) << ")\"\n";
                write_atomically(script, sh.str());
                run_slurm(script, todo.size(), slurm_args);
            }
        }
        const Json rows = gather(points);
        std::vector<std::string> axis_keys;
        for (const Axis& a : axes) axis_keys.push_back(a.key);
        const Answer answer = answer_of(rows, axis_keys, question, points.size());
        write_results(abs_out, rows, axis_keys, question, answer);
        const Summary summary = summarise(rows, points.size());
        std::printf("%s; %s/results.csv\n", summary.line(points.size()).c_str(), out.c_str());
        if (question.asked()) std::printf("%s\n", answer.line.c_str());
        std::fflush(stdout);
        if (report) {
            const std::string tool = std::string(BINOFEAT_SOURCE_DIR) + "/tools/report.py";
            if (exists("/usr/bin/python3") && exists(tool) && !rows.empty()) {
                std::vector<std::string> draw = {"/usr/bin/python3", tool, "sweep", abs_out};
                if (point_reports) draw.push_back("--reports");
                if (run_quietly(draw) != 0)
                    std::fprintf(
                        stderr,
                        "binofeat-explore: the sweep page could not be drawn (tools/report.py)\n");
            }
        }
        if (stop_signal() != 0) return 128 + stop_signal();
        return summary.failed + summary.interrupted + summary.not_run == 0 ? 0 : kExitPointsFailed;
    } catch (const std::exception& e) {
        return binofeat::cli::fail(prog, e.what());
    }
}
