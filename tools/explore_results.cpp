#include "explore_results.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

#include "explore_run.hpp"
#include "io/params.hpp"

namespace binofeat::explore {

std::string number_text(double v) {
    std::ostringstream os;
    os.precision(10);
    os << v;
    return os.str();
}

bool parse_number(const std::string& text, double& v) {
    char* end = nullptr;
    v = std::strtod(text.c_str(), &end);
    return !text.empty() && *end == '\0' && std::isfinite(v);
}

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

namespace {

// A value as the console shows it: numbers with 6 significant digits, text as it is.
std::string shown(const Json& v) {
    if (v.is_string()) {
        const std::string s = v.get<std::string>();
        return s.empty() ? "\"\"" : s;
    }
    if (v.is_number()) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
        return buf;
    }
    return v.dump();
}

// At most `keep` items joined by ", ", then "and N more".
std::string listed(const std::vector<std::string>& items, std::size_t keep) {
    std::string text;
    for (std::size_t i = 0; i < items.size() && i < keep; ++i) text += (i ? ", " : "") + items[i];
    if (items.size() > keep) text += " and " + std::to_string(items.size() - keep) + " more";
    return text;
}

}  // namespace

std::string point_key(const Setup& setup, const Point& p) {
    Json key;
    key["point"] = p.name;
    key["simulator"] = setup.simulator;
    Json parameters = setup.parameters.is_object() ? setup.parameters : Json::object();
    for (const auto& [k, v] : p.set) parameters[k] = v;
    key["parameters"] = parameters;
    key["frames"] = setup.frames;
    key["sim_args"] = setup.sim_args;
    key["inputs"] = setup.inputs.is_array() ? setup.inputs : Json::array();
    return key.dump();
}

std::string key_change(const Point& p) {
    const std::string path = p.dir + "/point.json";
    if (!exists(path)) return "no point.json (made by an older binofeat-explore)";
    nlohmann::json stored, now = nlohmann::json::parse(p.key);
    try {
        stored = nlohmann::json::parse(slurp(path));
    } catch (const std::exception&) {
        return "its point.json is not JSON";
    }
    if (stored == now) return "";
    std::vector<std::string> why, parameters;
    const nlohmann::json none = nlohmann::json::object();
    const nlohmann::json& was = stored.contains("parameters") ? stored["parameters"] : none;
    for (const auto& [k, v] : now["parameters"].items()) {
        if (!was.contains(k))
            parameters.push_back(k + " new");
        else if (was[k] != v)
            parameters.push_back(k + " " + shown(Json(was[k])) + " -> " + shown(Json(v)));
    }
    for (const auto& [k, v] : was.items())
        if (!now["parameters"].contains(k)) parameters.push_back(k + " gone");
    if (!parameters.empty())
        why.push_back("the configuration changed (" + listed(parameters, 3) + ")");
    const nlohmann::json& sim = now["simulator"];
    if (stored.value("simulator", none) != sim)
        why.push_back(stored.value("simulator", none).value("path", "") != sim.value("path", "")
                          ? "another simulator (" + sim.value("path", "") + ")"
                          : "the simulator binary changed");
    const auto text_of = [&](const char* field) { return stored.value(field, std::string()); };
    if (text_of("frames") != now.value("frames", ""))
        why.push_back(
            "--frames changed (" + (text_of("frames").empty() ? "default" : text_of("frames")) +
            " -> " + (now.value("frames", "").empty() ? "default" : now.value("frames", "")) + ")");
    if (text_of("sim_args") != now.value("sim_args", ""))
        why.push_back("--sim-args changed ('" + text_of("sim_args") + "' -> '" +
                      now.value("sim_args", "") + "')");
    if (stored.value("inputs", nlohmann::json::array()) != now["inputs"]) {
        std::vector<std::string> files;
        for (const auto& f : now["inputs"]) {
            const auto& old = stored.value("inputs", nlohmann::json::array());
            if (std::find(old.begin(), old.end(), f) == old.end())
                files.push_back(f.value("path", ""));
        }
        why.push_back("an input file changed (" + listed(files, 2) + ")");
    }
    return why.empty() ? "its point.json differs" : listed(why, why.size());
}

Setup setup_of(const std::string& sim, const Json& stats, const std::string& frames,
               const std::string& sim_args) {
    Setup setup;
    const FileIdentity simulator = identity(sim);
    setup.simulator = {{"path", sim}, {"bytes", simulator.bytes}, {"fnv1a64", content_hash(sim)}};
    setup.parameters = stats.value("config", Json::object());
    setup.frames = trim(frames);
    setup.sim_args = trim(sim_args);
    std::vector<std::string> named;
    std::stringstream words(sim_args);
    for (std::string w; words >> w;) {
        if (w.size() >= 2 && (w.front() == '\'' || w.front() == '"') && w.back() == w.front())
            w = w.substr(1, w.size() - 2);
        named.push_back(w);
    }
    for (const auto& [k, v] : setup.parameters.items())
        if (v.is_string() && !v.get<std::string>().empty()) named.push_back(v.get<std::string>());
    setup.inputs = Json::array();
    std::set<std::string> seen;
    for (const std::string& n : named) {
        if (!is_file(n) || !seen.insert(absolute_path(n)).second) continue;
        const FileIdentity id = identity(n);
        setup.inputs.push_back(
            {{"path", absolute_path(n)}, {"bytes", id.bytes}, {"mtime_ns", id.mtime_ns}});
    }
    return setup;
}

std::string rerun_line(const std::vector<std::string>& reasons) {
    std::vector<std::pair<std::string, std::size_t>> groups;
    for (const std::string& r : reasons) {
        auto it =
            std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == r; });
        if (it == groups.end())
            groups.emplace_back(r, 1);
        else
            ++it->second;
    }
    std::string line = std::to_string(reasons.size()) +
                       (reasons.size() == 1 ? " point re-run: " : " points re-run: ");
    for (std::size_t i = 0; i < groups.size() && i < 3; ++i)
        line += (i ? "; " : "") +
                (groups.size() == 1 ? "" : std::to_string(groups[i].second) + " ") +
                groups[i].first;
    if (groups.size() > 3) line += "; and " + std::to_string(groups.size() - 3) + " more reasons";
    return line;
}

std::optional<int> exit_code(const Point& p) {
    const std::string code = trim(slurp(p.dir + "/exit_code"));
    if (code.empty() || code.find_first_not_of("0123456789") != std::string::npos) return {};
    return std::atoi(code.c_str());
}

bool interrupted(const std::optional<int>& code) {
    return !code || *code == 129 || *code == 130 || *code == 143;
}

bool done(const Point& p) {
    return !interrupted(exit_code(p)) && key_change(p).empty();
}

std::vector<std::string> standard_figures() {
    return {"fps",
            "exit_fps",
            "frames_processed",
            "matches",
            "latency_p50_cycles",
            "latency_p99_cycles",
            "latency_cycles.p50",
            "latency_cycles.p95",
            "latency_cycles.p99",
            "latency_cycles.max",
            "ddr.utilisation",
            "ddr.MBps"};
}

Json figures_of(const Json& s) {
    Json r;
    r["fps"] = s["fps"];
    r["exit_fps"] = s["exit_fps"];
    r["bottleneck"] = s["bottleneck"];
    r["steady_state"] = s["steady_state"];
    r["frames_processed"] = s["frames_processed"];
    r["matches"] = s["matches"];
    const Json& lat = s["latency_cycles"];
    r["latency_p50_cycles"] = lat.value("p50", Json());
    r["latency_p99_cycles"] = lat.value("p99", Json());
    for (const char* q : {"p50", "p95", "p99", "max"})
        r[std::string("latency_cycles.") + q] = lat.value(q, Json());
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

Json row_of(const Point& p) {
    Json r;
    r["point"] = p.name;
    for (const auto& [k, v] : p.set) {
        double d = 0;
        r[k] = parse_number(v, d) ? Json(d) : Json(v);
    }
    const std::optional<int> code = exit_code(p);
    r["exit_code"] = code ? Json(*code) : Json();
    Json s;
    try {
        s = Json::parse(slurp(p.dir + "/stats.json"));
    } catch (const std::exception&) {
        s = Json();
    }
    if (interrupted(code)) {
        r["status"] = "interrupted";
        r["reason"] = s.is_object() && s.value("status", "") == "interrupted"
                          ? s["reason"]
                          : Json(code ? "stopped by a signal" : "did not finish (no exit_code)");
        if (!s.is_object()) return r;
    } else if (!s.is_object() || *code == 2) {
        const std::string err = slurp(p.dir + "/stderr.txt");
        r["status"] = "failed";
        r["reason"] = err.empty() ? std::string(s.is_object() ? "exit code 2" : "no stats.json")
                                  : trim(err.substr(0, err.find('\n')));
        return r;
    } else {
        r["status"] = s["status"];
        r["reason"] = s["reason"];
    }
    r.update(figures_of(s));
    return r;
}

Json gather(const std::vector<Point>& points) {
    Json rows = Json::array();
    for (const Point& p : points)
        if (is_folder(p.dir) && key_change(p).empty()) rows.push_back(row_of(p));
    return rows;
}

Goal parse_goal(const std::string& text) {
    const std::string usage = "--goal '" + text +
                              "': expected FIGURE OP NUMBER, OP one of >=, <=, >, <, == (e.g. "
                              "'fps>=162')";
    const auto at = text.find_first_of("<>=");
    if (at == std::string::npos || trim(text.substr(0, at)).empty())
        throw std::runtime_error(usage);
    Goal g;
    g.figure = trim(text.substr(0, at));
    const std::string rest = text.substr(at);
    for (const char* op : {">=", "<=", "==", ">", "<"})
        if (rest.compare(0, std::string(op).size(), op) == 0) {
            g.op = op;
            break;
        }
    if (g.op.empty()) throw std::runtime_error(usage);
    const std::string number = trim(rest.substr(g.op.size()));
    if (!parse_number(number, g.target))
        throw std::runtime_error("--goal '" + text + "': '" + number + "' is not a number");
    g.text = g.figure + g.op + number;
    return g;
}

bool Goal::met(double v) const {
    if (op == ">=") return v >= target;
    if (op == "<=") return v <= target;
    if (op == ">") return v > target;
    if (op == "<") return v < target;
    return std::abs(v - target) <= 1e-9 * std::max(std::abs(target), 1.0);
}

double Goal::shortfall(double v) const {
    if (met(v)) return 0;
    const double scale = std::max(std::abs(target), 1e-12);
    if (op == ">=" || op == ">") return std::max(target - v, 1e-12) / scale;
    if (op == "<=" || op == "<") return std::max(v - target, 1e-12) / scale;
    return std::abs(v - target) / scale;
}

namespace {

std::optional<double> number_in(const Json& row, const std::string& figure) {
    if (!row.contains(figure) || !row[figure].is_number()) return {};
    return row[figure].get<double>();
}

}  // namespace

void check_figure(const std::string& figure, const std::string& option,
                  const std::vector<std::string>& known) {
    if (std::find(known.begin(), known.end(), figure) != known.end()) return;
    // The names within a few edits, else those that share its first part or contain it.
    std::vector<std::pair<std::size_t, std::string>> near;
    const std::string family = figure.substr(0, figure.find('.'));
    for (const std::string& k : known) {
        const std::size_t d = edit_distance(figure, k);
        if (d <= std::max<std::size_t>(2, figure.size() / 3) ||
            k.compare(0, family.size() + 1, family + ".") == 0 ||
            k.find(figure) != std::string::npos)
            near.emplace_back(d, k);
    }
    std::sort(near.begin(), near.end());
    std::vector<std::string> names;
    for (const auto& n : near) names.push_back(n.second);
    throw std::runtime_error(option + ": unknown figure '" + figure + "' (" +
                             (names.empty() ? "the figures are the columns of results.csv"
                                            : "close names: " + listed(names, 6)) +
                             ")");
}

Answer answer_of(const Json& rows, const std::vector<std::string>& axes, const Question& q,
                 std::size_t points) {
    Answer a;
    a.nearest = Json::array();
    if (!q.asked()) {
        a.reason = "no question asked (--goal, --minimize)";
        return a;
    }
    const auto values_of = [&](const Json& row) {
        Json v = Json::object();
        for (const std::string& k : axes) v[k] = row.contains(k) ? row[k] : Json();
        return v;
    };
    // The points without results: not run (no row) or interrupted.
    std::size_t unrun = points > rows.size() ? points - rows.size() : 0;
    for (const Json& row : rows) unrun += row.value("status", "") == "interrupted";
    std::optional<std::size_t> best;
    double least = 0;
    struct Miss {
        double distance;
        std::size_t index;
        Json entry;
        std::string text;
    };
    std::vector<Miss> misses;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Json& row = rows[i];
        const std::string status = row.value("status", "");
        Json missed = Json::array();
        std::vector<std::string> said;
        double far = 0;
        if (status != "ok") {
            missed.push_back({{"goal", "status ok"}, {"value", status}});
            said.push_back(status + (row.contains("reason") ? ": " + shown(row["reason"]) : ""));
        }
        for (const Goal& g : q.goals) {
            const auto v = number_in(row, g.figure);
            if (v && g.met(*v)) continue;
            missed.push_back({{"goal", g.text}, {"value", v ? Json(*v) : Json()}});
            said.push_back(v ? g.figure + " " + shown(Json(*v)) + ", not " + g.op +
                                   shown(Json(g.target))
                             : "no " + g.figure);
            far += v ? g.shortfall(*v) : std::numeric_limits<double>::infinity();
        }
        const auto m = q.minimize.empty() ? std::optional<double>(0) : number_in(row, q.minimize);
        if (!m) {
            missed.push_back({{"goal", "a value of " + q.minimize}, {"value", Json()}});
            said.push_back("no " + q.minimize);
            far = std::numeric_limits<double>::infinity();
        }
        if (missed.empty()) {
            ++a.qualifying;
            if (!best || *m < least) {
                best = i;
                least = *m;
            }
        } else {
            misses.push_back({far,
                              i,
                              {{"point", row["point"]},
                               {"values", values_of(row)},
                               {"status", status},
                               {"missed", missed}},
                              row.value("point", "") + " (" + listed(said, said.size()) + ")"});
        }
    }
    std::string goals;
    for (const Goal& g : q.goals) goals += (goals.empty() ? "" : ", ") + g.text;
    if (best) {
        const Json& row = rows[*best];
        Json figures = Json::object();
        std::string values, shown_figures;
        for (const Goal& g : q.goals) figures[g.figure] = row[g.figure];
        if (!q.minimize.empty()) figures[q.minimize] = row[q.minimize];
        const Json point_values = values_of(row);
        for (const auto& [k, v] : point_values.items())
            values += (values.empty() ? "" : ", ") + k + "=" + shown(v);
        for (const auto& [k, v] : figures.items())
            shown_figures += (shown_figures.empty() ? "" : ", ") + k + " " + shown(v);
        a.answer = {{"point", row["point"]}, {"values", point_values}, {"figures", figures}};
        a.line = "answer: " + values + ": " + shown_figures + " (" + row.value("point", "") + "; " +
                 std::to_string(a.qualifying) + " of " + std::to_string(points) + " points are ok" +
                 (goals.empty() ? "" : " and meet " + goals) + "; " +
                 (q.minimize.empty() ? "the first in grid order, --minimize FIGURE chooses by a "
                                       "figure"
                                     : "the least " + q.minimize) +
                 ")" +
                 (unrun == 0 ? ""
                             : "; " + std::to_string(unrun) +
                                   " points have no results (not run or interrupted), a better one "
                                   "may be among "
                                   "them");
        return a;
    }
    std::stable_sort(misses.begin(), misses.end(),
                     [](const Miss& x, const Miss& y) { return x.distance < y.distance; });
    std::vector<std::string> nearest;
    for (std::size_t i = 0; i < misses.size() && i < 3; ++i) {
        a.nearest.push_back(misses[i].entry);
        nearest.push_back(misses[i].text);
    }
    const std::string reason =
        rows.empty() ? "no point has results"
                     : "no point is ok" + (goals.empty() ? "" : " and meets " + goals) +
                           "; the nearest: " + listed(nearest, nearest.size());
    a.reason =
        reason + (unrun == 0
                      ? ""
                      : "; " + std::to_string(unrun) + " of " + std::to_string(points) +
                            " points have no results (not run or interrupted: resume to run them)");
    const std::string& said = a.reason.get_ref<const std::string&>();
    a.line = "answer: none: " + said;
    return a;
}

void write_results(const std::string& out, const Json& rows, const std::vector<std::string>& axes,
                   const Question& q, const Answer& answer) {
    std::vector<std::string> columns;
    for (const Json& r : rows)
        for (const auto& [k, v] : r.items())
            if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
    std::ostringstream csv;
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
                    std::string quoted = "\"";
                    for (char c : t) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
                    t = quoted + "\"";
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
    Json goals = Json::array();
    for (const Goal& g : q.goals)
        goals.push_back(
            {{"goal", g.text}, {"figure", g.figure}, {"op", g.op}, {"value", g.target}});
    Json results;
    results["points"] = rows;
    results["axes"] = axes;
    results["goals"] = goals;
    results["minimize"] = q.minimize.empty() ? Json() : Json(q.minimize);
    results["answer"] = answer.answer;
    results["answer_reason"] = answer.reason;
    results["nearest"] = answer.nearest;
    write_atomically(out + "/results.json", results.dump(2) + "\n");
    write_atomically(out + "/results.csv", csv.str());
}

Summary summarise(const Json& rows, std::size_t points) {
    Summary s;
    for (const Json& r : rows) {
        const std::string status = r["status"].is_string() ? r["status"].get<std::string>() : "";
        if (status == "ok") {
            ++s.ok;
        } else if (status == "degraded") {
            ++s.degraded;
        } else if (status == "failed") {
            ++s.failed;
        } else if (status == "interrupted") {
            ++s.interrupted;
        } else {
            ++s.other[status.empty() ? "no status" : status];
        }
    }
    s.not_run = points - rows.size();
    return s;
}

std::string Summary::line(std::size_t points) const {
    std::size_t others = 0;
    std::string names;
    for (const auto& [status, n] : other) {
        others += n;
        names += (names.empty() ? " (" : ", ") + std::to_string(n) + " " + status;
    }
    return std::to_string(points) + " points: " + std::to_string(ok) + " ok, " +
           std::to_string(degraded) + " degraded, " + std::to_string(failed) + " failed, " +
           std::to_string(interrupted) + " interrupted, " + std::to_string(others) + " other" +
           (names.empty() ? "" : names + ")") +
           (not_run ? ", " + std::to_string(not_run) + " not run" : "");
}

}  // namespace binofeat::explore
