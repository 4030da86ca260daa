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
    "usage: binofeat-explore [--config FILE] [--set key=value]... --sweep key=values...\n"
    "                        [--sweep-file FILE] [--max-points N] [--frames N|auto]\n"
    "                        [--sim-args \"...\"] [--out DIR] [--engine local|parallel|slurm]\n"
    "                        [--jobs N] [--sshloginfile FILE] [--slurm-args \"...\"] [--sim PATH]\n"
    "                        [--accuracy] [--no-report]\n"
    "values: v1,v2,...   or a range a:b:+step (add) or a:b:xfactor (multiply), b included.\n"
    "A sweep file has one axis per line, in the config format: key = v1, v2, ... (or a range).\n"
    "Several axes make a grid of at most --max-points points (default 10000). Each point runs\n"
    "binofeat-sim in DIR/points/<name>; DIR/results.csv, DIR/results.json and DIR/index.html\n"
    "gather them. Every value, DIR and the engine are checked before anything runs; DIR is new,\n"
    "empty or an earlier sweep, whose points already done are not run again.\n"
    "SIGINT, SIGTERM, SIGHUP: no new point starts, the running ones stop at a frame boundary\n"
    "(through GNU parallel they finish), the results are written; a second signal: the points\n"
    "stop at once and nothing is gathered. An interrupted point runs again on resume.\n"
    "Exit status: 0 every point ran (ok, degraded, unsustainable, ...), 2 bad input (nothing\n"
    "run or written) or a result file that cannot be written, 5 a point failed (no stats.json,\n"
    "or binofeat-sim exited 2), was interrupted or did not run, 130/143/129 stopped by\n"
    "SIGINT/SIGTERM/SIGHUP.\n";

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

std::string absolute(const std::string& p) {
    char* r = realpath(p.c_str(), nullptr);
    if (r == nullptr) return p;
    std::string s = r;
    std::free(r);
    return s;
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
        // The simulator beside this program (found through /proc, so a call through PATH works).
        std::string self = absolute("/proc/self/exe");
        if (self == "/proc/self/exe") self = absolute(argv[0]);
        std::string sim = self.substr(0, self.rfind('/') + 1) + "binofeat-sim";
        int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        bool report = true;
        binofeat::cli::Args args(argc, argv);
        while (!args.done()) {
            const std::string opt = args.next_option();
            if (opt == "--config") {
                const std::string f = args.value(opt);
                if (!is_file(f)) throw std::runtime_error("cannot read config file '" + f + "'");
                base.insert(base.end(), {"--config", absolute(f)});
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
                sim = absolute(args.value(opt));
            } else if (opt == "--accuracy") {
                sim_args += " --accuracy";
            } else if (opt == "--no-report") {
                report = false;
            } else if (opt == "--help" || opt == "-h") {
                std::cout << kUsage;
                return 0;
            } else {
                throw std::runtime_error("unknown option '" + opt + "' (see --help)");
            }
        }
        // Everything is checked before anything is made: the axes and the grid's size, then
        // --out, every value of every axis (one binofeat-sim --list-params), then the engine.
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
        check_out(out);
        check_values(sim, base, axes, frames, sim_args);
        check_engine(engine);
        if (stop_signal() != 0) return 128 + stop_signal();
        // The sweep's folder, marked as one.
        if (!is_folder(out) && mkdir(out.c_str(), 0777) != 0)
            throw std::runtime_error("cannot create '" + out + "': " + std::strerror(errno));
        const std::string abs_out = absolute(out);
        if (!exists(abs_out + "/" + kMarker))
            write_atomically(abs_out + "/" + kMarker,
                             "A binofeat-explore sweep: points/<name>/ holds each design point, "
                             "results.csv and results.json gather them (docs/explore.md).\n");
        if (!is_folder(abs_out + "/points") && mkdir((abs_out + "/points").c_str(), 0777) != 0)
            throw std::runtime_error("cannot create '" + abs_out +
                                     "/points': " + std::strerror(errno));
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
            p.dir = abs_out + "/points/" + p.name;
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
            if (!sim_args.empty()) cmd += " " + sim_args;
            // The exit code marks the point done; a point's stderr is kept beside its results.
            // The shell traps the stop signals, so it outlives them: it waits for binofeat-sim
            // (which stops at a frame boundary, 130/143/129) and records its exit code.
            const std::string code = quote(p.dir + "/exit_code");
            p.command = "trap : INT TERM HUP; mkdir -p " + quote(p.dir) + " && rm -f " + code +
                        " && " + cmd + " >" + quote(p.dir + "/summary.txt") + " 2>" +
                        quote(p.dir + "/stderr.txt") + "; echo $? >" + code + ".tmp && mv -f " +
                        code + ".tmp " + code;
            points.push_back(p);
        }
        std::vector<std::string> todo;
        for (const Point& p : points)
            if (!done(p)) todo.push_back(p.command);
        const std::size_t skipped = points.size() - todo.size();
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
                run_parallel(list, jobs, absolute(sshlogins), abs_out + "/parallel.log");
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
        const Json rows = write_results(abs_out, points);
        const Summary summary = summarise(rows, points.size());
        std::printf("%s; %s/results.csv\n", summary.line(points.size()).c_str(), out.c_str());
        std::fflush(stdout);
        if (report) {
            const std::string tool = std::string(BINOFEAT_SOURCE_DIR) + "/tools/report.py";
            if (exists("/usr/bin/python3") && exists(tool) && !rows.empty()) {
                if (run_quietly({"/usr/bin/python3", tool, "sweep", abs_out}) != 0)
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
