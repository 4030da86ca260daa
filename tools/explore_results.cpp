#include "explore_results.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "explore_run.hpp"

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

std::optional<int> exit_code(const Point& p) {
    const std::string code = trim(slurp(p.dir + "/exit_code"));
    if (code.empty() || code.find_first_not_of("0123456789") != std::string::npos) return {};
    return std::atoi(code.c_str());
}

bool interrupted(const std::optional<int>& code) {
    return !code || *code == 129 || *code == 130 || *code == 143;
}

bool done(const Point& p) {
    return !interrupted(exit_code(p));
}

namespace {

// A point with a folder has been started (its command makes it): a row of the table.
bool started(const Point& p) {
    return is_folder(p.dir);
}

}  // namespace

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

Json write_results(const std::string& out, const std::vector<Point>& points) {
    Json rows = Json::array();
    std::vector<std::string> columns;
    for (const Point& p : points) {
        if (!started(p)) continue;
        Json r = row_of(p);
        for (const auto& [k, v] : r.items())
            if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
        rows.push_back(r);
    }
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
    write_atomically(out + "/results.json", rows.dump(2) + "\n");
    write_atomically(out + "/results.csv", csv.str());
    return rows;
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
