// binofeat-explore: architecture-exploration sweeps. A base configuration plus axes
// (--sweep key=v1,v2,... or key=a:b:+s / a:b:xf ranges, or a sweep file) make a grid of design
// points; every point is one binofeat-sim run in DIR/points/<name>/, run by an existing engine
// (local processes, GNU parallel over ssh logins, or a Slurm job array); the figures of every
// point are gathered into DIR/results.csv and DIR/results.json, and tools/report.py draws
// DIR/index.html. A point that already has its results is not run again (resumable); a point
// that failed or could not keep up is a row with its status. docs/explore.md.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"

namespace {

using Json = nlohmann::ordered_json;

const char* kUsage =
    "usage: binofeat-explore [--config FILE] [--set key=value]... --sweep key=values...\n"
    "                        [--sweep-file FILE] [--frames N|auto] [--sim-args \"...\"]\n"
    "                        [--out DIR] [--engine local|parallel|slurm] [--jobs N]\n"
    "                        [--sshloginfile FILE] [--slurm-args \"...\"] [--sim PATH] "
    "[--no-report]\n"
    "values: v1,v2,...   or a range a:b:+step (add) or a:b:xfactor (multiply), b included.\n"
    "A sweep file has one axis per line, in the config format: key = v1, v2, ... (or a range).\n"
    "Several axes make a grid. Each point runs binofeat-sim in DIR/points/<name>; "
    "DIR/results.csv,\n"
    "DIR/results.json and DIR/index.html gather them. Points already done are not run again.\n";

struct Axis {
    std::string key;
    std::vector<std::string> values;
};

std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

std::string number_text(double v) {
    std::ostringstream os;
    os.precision(10);
    os << v;
    return os.str();
}

// "1,2,4" or "1:16:x2" or "0.5:2:+0.5".
std::vector<std::string> expand(const std::string& key, const std::string& spec) {
    std::vector<std::string> out;
    const auto c1 = spec.find(':');
    if (c1 != std::string::npos && spec.find(',') == std::string::npos) {
        const auto c2 = spec.find(':', c1 + 1);
        if (c2 == std::string::npos)
            throw std::runtime_error("--sweep " + key + ": a range is a:b:+step or a:b:xfactor");
        char* end = nullptr;
        const double a = std::strtod(spec.substr(0, c1).c_str(), &end);
        const double b = std::strtod(spec.substr(c1 + 1, c2 - c1 - 1).c_str(), &end);
        const std::string step = spec.substr(c2 + 1);
        if (step.size() < 2 || (step[0] != '+' && step[0] != 'x'))
            throw std::runtime_error("--sweep " + key + ": the step is +s or xf, got '" + step +
                                     "'");
        const double s = std::strtod(step.c_str() + 1, &end);
        if (*end != '\0' || !(s > 0) || (step[0] == 'x' && !(s > 1)) || !(a <= b))
            throw std::runtime_error("--sweep " + key + ": bad range '" + spec + "'");
        for (double v = a; v <= b * (1 + 1e-12) && out.size() < 10000;
             v = step[0] == '+' ? v + s : v * s)
            out.push_back(number_text(v));
        return out;
    }
    std::stringstream ss(spec);
    for (std::string v; std::getline(ss, v, ',');) {
        v = trim(v);
        if (v.empty())
            throw std::runtime_error("--sweep " + key + ": an empty value in '" + spec + "'");
        out.push_back(v);
    }
    if (out.empty()) throw std::runtime_error("--sweep " + key + " has no values");
    return out;
}

Axis parse_axis(const std::string& text) {
    const auto eq = text.find('=');
    if (eq == std::string::npos)
        throw std::runtime_error("--sweep expects key=values, got '" + text + "'");
    Axis a{trim(text.substr(0, eq)), {}};
    a.values = expand(a.key, trim(text.substr(eq + 1)));
    return a;
}

bool exists(const std::string& p) {
    struct stat st {};
    return stat(p.c_str(), &st) == 0;
}

std::string slurp(const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// A shell word.
std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string absolute(const std::string& p) {
    char* r = realpath(p.c_str(), nullptr);
    if (r == nullptr) return p;
    std::string s = r;
    std::free(r);
    return s;
}

struct Point {
    std::string name;                                      // folder under DIR/points
    std::vector<std::pair<std::string, std::string>> set;  // the swept values
    std::string dir, command;
};

// Safe as a folder name: key=value pairs joined by '_'.
std::string point_name(std::size_t index,
                       const std::vector<std::pair<std::string, std::string>>& set) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04zu", index);
    std::string n = buf;
    for (const auto& [k, v] : set) {
        n += "_" + k + "=" + v;
    }
    for (char& c : n)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '=' || c == '_' ||
              c == '-'))
            c = '-';
    return n;
}

bool done(const Point& p) {
    return exists(p.dir + "/exit_code");
}

// The figures of one point, as a row of the results table.
Json row_of(const Point& p) {
    Json r;
    r["point"] = p.name;
    for (const auto& [k, v] : p.set) {
        char* end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        r[k] = *end == '\0' && !v.empty() ? Json(d) : Json(v);
    }
    const std::string code = trim(slurp(p.dir + "/exit_code"));
    r["exit_code"] = code.empty() ? Json() : Json(std::atoi(code.c_str()));
    Json s;
    try {
        s = Json::parse(slurp(p.dir + "/stats.json"));
    } catch (const std::exception&) {
        s = Json();
    }
    if (!s.is_object()) {
        const std::string err = slurp(p.dir + "/stderr.txt");
        r["status"] = "failed";
        r["reason"] = trim(err.substr(0, err.find('\n')));
        return r;
    }
    r["status"] = s["status"];
    r["reason"] = s["reason"];
    r["fps"] = s["fps"];
    r["exit_fps"] = s["exit_fps"];
    r["bottleneck"] = s["bottleneck"];
    r["steady_state"] = s["steady_state"];
    r["frames_processed"] = s["frames_processed"];
    r["matches"] = s["matches"];
    const Json& lat = s["latency_cycles"];
    r["latency_p50_cycles"] = lat.value("p50", Json());
    r["latency_p99_cycles"] = lat.value("p99", Json());
    for (const auto& [b, st] : s["stages"].items())
        if (st.contains("window_utilisation")) r["utilisation." + b] = st["window_utilisation"];
    for (const auto& [b, buf] : s["buffers"].items()) r["max." + b] = buf["max"];
    for (const auto& [k, v] : s["drops"].items()) r["drops." + k] = v;
    const Json& ddr = s["ddr"];
    r["ddr.utilisation"] = ddr.value("utilisation", Json());
    const double sec =
        s.value("simulated_cycles", 0.0) / (s["config"].value("soc.pl_clock_mhz", 100.0) * 1e6);
    const double bytes = ddr.value("bytes_read", 0.0) + ddr.value("bytes_written", 0.0);
    r["ddr.MBps"] = sec > 0 ? bytes / sec / 1e6 : 0.0;
    if (ddr.contains("device")) r["ddr.efficiency"] = ddr["device"]["efficiency"];
    if (s.contains("accuracy")) {
        for (const char* kind : {"stereo", "trace"}) {
            r[std::string(kind) + "_precision"] = s["accuracy"][kind]["precision"];
            r[std::string(kind) + "_recall"] = s["accuracy"][kind]["recall"];
        }
    }
    if (s.contains("resources") && s["resources"].contains("total"))
        for (const auto& [k, v] : s["resources"]["total"].items()) r["resources." + k] = v;
    return r;
}

void write_results(const std::string& out, const std::vector<Point>& points) {
    Json rows = Json::array();
    std::vector<std::string> columns;
    for (const Point& p : points) {
        if (!done(p)) continue;
        Json r = row_of(p);
        for (const auto& [k, v] : r.items())
            if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
        rows.push_back(r);
    }
    std::ofstream js(out + "/results.json");
    js << rows.dump(2) << "\n";
    std::ofstream csv(out + "/results.csv");
    for (std::size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << columns[i];
    csv << "\n";
    for (const Json& r : rows) {
        for (std::size_t i = 0; i < columns.size(); ++i) {
            if (i) csv << ",";
            const Json v = r.contains(columns[i]) ? r[columns[i]] : Json();
            if (v.is_null()) continue;
            if (v.is_string()) {
                std::string t = v.get<std::string>();
                if (t.find_first_of(",\"\n") != std::string::npos) {
                    std::string q = "\"";
                    for (char c : t) q += c == '"' ? std::string("\"\"") : std::string(1, c);
                    t = q + "\"";
                }
                csv << t;
            } else if (v.is_number_float()) {
                csv << number_text(v.get<double>());
            } else {
                csv << v.dump();
            }
        }
        csv << "\n";
    }
}

int run_shell(const std::string& cmd) {
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

// Local engine: up to `jobs` points at once, with a progress line.
void run_local(std::vector<Point*>& todo, int jobs, std::size_t skipped) {
    std::mutex m;
    std::size_t next = 0, finished = 0, running = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto progress = [&] {
        const double el =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::size_t left = todo.size() - finished - running;
        const double eta = finished > 0 ? el / static_cast<double>(finished) *
                                              static_cast<double>(todo.size() - finished)
                                        : 0;
        std::fprintf(
            stderr,
            "\rbinofeat-explore: %zu done (%zu skipped), %zu running, %zu left, ETA %.0f s   ",
            finished + skipped, skipped, running, left, eta);
    };
    std::vector<std::thread> pool;
    for (int w = 0; w < jobs; ++w) {
        pool.emplace_back([&] {
            while (true) {
                Point* p = nullptr;
                {
                    std::lock_guard<std::mutex> lock(m);
                    if (next >= todo.size()) return;
                    p = todo[next++];
                    ++running;
                    progress();
                }
                run_shell(p->command);
                std::lock_guard<std::mutex> lock(m);
                --running;
                ++finished;
                progress();
            }
        });
    }
    for (auto& t : pool) t.join();
    std::fprintf(stderr, "\n");
}

}  // namespace

int main(int argc, char** argv) {
    const char* prog = "binofeat-explore";
    try {
        std::vector<std::string> base;  // --config / --set arguments passed on
        std::vector<Axis> axes;
        std::string out = "explore", engine = "local", sshlogins, sim_args, frames, slurm_args;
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
                if (!exists(f)) throw std::runtime_error("cannot read config file '" + f + "'");
                base.push_back("--config " + quote(absolute(f)));
            } else if (opt == "--set") {
                base.push_back("--set " + quote(args.value(opt)));
            } else if (opt == "--sweep") {
                axes.push_back(parse_axis(args.value(opt)));
            } else if (opt == "--sweep-file") {
                const std::string f = args.value(opt);
                std::ifstream in(f);
                if (!in) throw std::runtime_error("cannot read sweep file '" + f + "'");
                int n = 0;
                for (std::string line; std::getline(in, line);) {
                    ++n;
                    const auto hash = line.find('#');
                    if (hash != std::string::npos) line.resize(hash);
                    line = trim(line);
                    if (line.empty()) continue;
                    try {
                        axes.push_back(parse_axis(line));
                    } catch (const std::exception& e) {
                        throw std::runtime_error(f + ":" + std::to_string(n) + ": " + e.what());
                    }
                }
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
                jobs = std::atoi(args.value(opt).c_str());
                if (jobs < 1) throw std::runtime_error("--jobs needs at least 1");
            } else if (opt == "--sshloginfile") {
                sshlogins = args.value(opt);
                if (!exists(sshlogins))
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
        if (axes.empty()) throw std::runtime_error("no --sweep axis (see --help)");
        if (engine == "parallel" && sshlogins.empty())
            throw std::runtime_error("--engine parallel needs --sshloginfile FILE");
        if (!exists(sim)) throw std::runtime_error("no simulator at '" + sim + "' (use --sim)");
        for (std::size_t i = 0; i < axes.size(); ++i)
            for (std::size_t j = 0; j < i; ++j)
                if (axes[i].key == axes[j].key)
                    throw std::runtime_error("axis '" + axes[i].key + "' is swept twice");
        // Check every parameter name (and the base configuration) before anything runs.
        {
            std::string check = quote(sim);
            for (const std::string& b : base) check += " " + b;
            for (const Axis& a : axes) check += " --set " + quote(a.key + "=" + a.values.front());
            if (run_shell(check + " --list-params >/dev/null 2>" + quote(out + ".check.txt") +
                          "") != 0) {
                const std::string err = slurp(out + ".check.txt");
                std::remove((out + ".check.txt").c_str());
                throw std::runtime_error(trim(err.substr(
                    err.rfind("error: ") == std::string::npos ? 0 : err.rfind("error: ") + 7)));
            }
            std::remove((out + ".check.txt").c_str());
        }
        mkdir(out.c_str(), 0777);
        mkdir((out + "/points").c_str(), 0777);
        const std::string abs_out = absolute(out);
        // The grid.
        std::vector<Point> points;
        std::size_t total = 1;
        for (const Axis& a : axes) total *= a.values.size();
        if (total > 100000)
            throw std::runtime_error("the grid has " + std::to_string(total) +
                                     " points (at most 100000)");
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
            for (const std::string& b : base) cmd += " " + b;
            for (const auto& [k, v] : p.set) cmd += " --set " + quote(k + "=" + v);
            if (!frames.empty()) cmd += " --frames " + quote(frames);
            if (!sim_args.empty()) cmd += " " + sim_args;
            // The exit code marks the point done; a point's stderr is kept beside its results.
            p.command = "mkdir -p " + quote(p.dir) + " && " + cmd + " >" +
                        quote(p.dir + "/summary.txt") + " 2>" + quote(p.dir + "/stderr.txt") +
                        "; echo $? >" + quote(p.dir + "/exit_code");
            points.push_back(p);
        }
        std::vector<Point*> todo;
        for (Point& p : points)
            if (!done(p)) todo.push_back(&p);
        const std::size_t skipped = points.size() - todo.size();
        std::fprintf(stderr,
                     "binofeat-explore: %zu points, %zu already done, %zu to run (%s engine)\n",
                     points.size(), skipped, todo.size(), engine.c_str());
        if (!todo.empty()) {
            const std::string list = abs_out + "/commands.txt";
            {
                std::ofstream cmds(list);
                for (const Point* p : todo) cmds << p->command << "\n";
            }
            if (engine == "local") {
                run_local(todo, jobs, skipped);
            } else if (engine == "parallel") {
                // GNU parallel runs the commands on the ssh logins (the paths must be the same
                // there: a shared folder); --joblog keeps what ran where.
                const int rc = run_shell("parallel --will-cite --jobs " + std::to_string(jobs) +
                                         " --sshloginfile " + quote(absolute(sshlogins)) +
                                         " --joblog " + quote(abs_out + "/parallel.log") +
                                         " :::: " + quote(list) + " >/dev/null");
                if (rc != 0)
                    std::fprintf(stderr, "binofeat-explore: parallel exited with %d\n", rc);
            } else {
                // One Slurm array task per point; sbatch --wait returns when all have finished.
                const std::string script = abs_out + "/slurm_job.sh";
                {
                    std::ofstream sh(script);
                    sh << "#!/bin/bash\n#SBATCH --job-name=binofeat-explore\n#SBATCH --output="
                       << abs_out << "/points/slurm-%A_%a.log\n"
                       << "line=$((SLURM_ARRAY_TASK_ID + 1))\n"
                       << "eval \"$(sed -n \"${line}p\" " << quote(list) << ")\"\n";
                }
                const int rc =
                    run_shell("sbatch --wait --quiet --array=0-" + std::to_string(todo.size() - 1) +
                              " " + slurm_args + " " + quote(script) + " >/dev/null");
                if (rc != 0) std::fprintf(stderr, "binofeat-explore: sbatch exited with %d\n", rc);
            }
        }
        write_results(abs_out, points);
        std::size_t rows = 0;
        for (const Point& p : points) rows += done(p) ? 1 : 0;
        std::printf("%zu of %zu points in %s/results.csv\n", rows, points.size(), out.c_str());
        if (report) {
            const std::string tool = std::string(BINOFEAT_SOURCE_DIR) + "/tools/report.py";
            if (exists("/usr/bin/python3") && exists(tool)) {
                if (run_shell("/usr/bin/python3 " + quote(tool) + " sweep " + quote(abs_out) +
                              " >/dev/null") != 0)
                    std::fprintf(
                        stderr,
                        "binofeat-explore: the sweep page could not be drawn (tools/report.py)\n");
            }
        }
        return rows == points.size() ? 0 : 1;
    } catch (const std::exception& e) {
        return binofeat::cli::fail(prog, e.what());
    }
}
