#include "baseline.hpp"

#include <fnmatch.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace binofeat::baseline {

namespace {

void put(Json& out, const std::string& name, const Json& v) {
    if (v.is_number() || v.is_string() || v.is_boolean()) out[name] = v;
}

// Every number under `j` (objects only; arrays are left out), named by its path.
void numbers(Json& out, const std::string& prefix, const Json& j) {
    if (j.is_object()) {
        for (const auto& [k, v] : j.items()) numbers(out, prefix + "." + k, v);
    } else if (j.is_number()) {
        out[prefix] = j;
    }
}

std::string text(const Json& v) {
    if (v.is_null()) return "(none)";
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number_float()) {
        std::ostringstream os;
        os << std::setprecision(10) << v.get<double>();
        return os.str();
    }
    return v.dump();
}

bool within(const Json& expected, const Json& actual, double tolerance) {
    if (expected.is_number() && actual.is_number()) {
        const double e = expected.get<double>(), a = actual.get<double>();
        if (tolerance <= 0) return e == a;
        return std::fabs(a - e) <= tolerance * std::max(std::fabs(e), 1e-300);
    }
    return expected == actual;
}

std::string kind(const Json& j) {
    if (j.is_array()) return "a JSON array";
    if (j.is_string()) return "a JSON string";
    if (j.is_number()) return "a bare number";
    if (j.is_boolean()) return "a JSON boolean";
    if (j.is_null()) return "JSON null";
    return "an object";
}

// `actual` against `expected` in %, signed: one decimal from 1 % up ("-27.9 %", "-1.0 %"), two
// significant digits below ("+0.37 %", "-0.20 %", "+0.0012 %"), "0 %" if equal; "-" where there
// is no relative change (not numbers, a figure on one side only, an expected 0).
std::string change(const Json& expected, const Json& actual) {
    if (!expected.is_number() || !actual.is_number()) return "-";
    const double e = expected.get<double>(), a = actual.get<double>();
    if (a == e) return "0 %";
    if (e == 0) return "-";
    const double percent = 100 * (a - e) / std::fabs(e);
    char out[32];
    std::snprintf(out, sizeof out, std::fabs(percent) >= 0.995 ? "%+.1f %%" : "%#+.2g %%", percent);
    return out;
}

// The comma-separated globs of `list` ("fps, latency_cycles.*"), each trimmed of blanks.
std::vector<std::string> split_patterns(const std::string& list) {
    std::vector<std::string> out;
    std::size_t begin = 0;
    while (true) {
        const std::size_t end = list.find(',', begin);
        std::string p = list.substr(begin, end == std::string::npos ? end : end - begin);
        const std::size_t first = p.find_first_not_of(" \t"), last = p.find_last_not_of(" \t");
        out.push_back(first == std::string::npos ? "" : p.substr(first, last - first + 1));
        if (end == std::string::npos) return out;
        begin = end + 1;
    }
}

bool matches(const std::string& pattern, const std::string& name) {
    return fnmatch(pattern.c_str(), name.c_str(), 0) == 0;
}

// Whether figure `name` counts in a comparison with `doc`: every figure of a run or of a
// baseline made of every figure; with a baseline's "figure_patterns", the ones they match.
bool in_scope(const Json& doc, const std::string& name) {
    if (!doc.is_object() || !doc.contains("figure_patterns") || !problem(doc).empty()) return true;
    for (const Json& p : doc["figure_patterns"])
        if (matches(p.get<std::string>(), name)) return true;
    return false;
}

// Every figure of `expected` ({name: {"value", "tolerance"}}) against `actual` ({name: value}),
// with the tolerances of `tolerances` (the same form; a figure it lacks is exact), leaving out
// the figures outside the scope of `scope_a` or `scope_b` (in_scope()). A figure on one side
// only is a failure.
std::vector<Row> rows_of(const Json& expected, const Json& actual, const Json& tolerances,
                         const Json& scope_a, const Json& scope_b) {
    const auto counts = [&](const std::string& name) {
        return in_scope(scope_a, name) && in_scope(scope_b, name);
    };
    std::vector<Row> rows;
    for (const auto& [name, entry] : expected.items()) {
        if (!counts(name)) continue;
        const Json e = entry.value("value", Json());
        const double tol =
            tolerances.contains(name) ? tolerances[name].value("tolerance", 0.0) : 0.0;
        const Json a = actual.contains(name) ? actual[name] : Json();
        rows.push_back(
            {name, text(e), text(a), change(e, a), tol, !a.is_null() && within(e, a, tol)});
    }
    for (const auto& [name, v] : actual.items())
        if (!expected.contains(name) && counts(name))
            rows.push_back({name, "(none)", text(v), "-", 0, false});
    return rows;
}

// The figure names a "matches no figure" message gives as examples.
const char* kExampleFigures = "(e.g. fps, latency_cycles.p99, ...)";

// The relative tolerance of a tolerance spec's REL: a finite number >= 0.
double relative_tolerance(const std::string& spec, const std::string& rel) {
    char* end = nullptr;
    const double v = rel.empty() ? -1 : std::strtod(rel.c_str(), &end);
    if (rel.empty() || *end != '\0' || !std::isfinite(v) || v < 0)
        throw std::invalid_argument("--tolerance: '" + spec + "': '" + rel +
                                    "' is not a relative tolerance >= 0 (0.01 is 1 %)");
    return v;
}

// A run's or a baseline's figures as {name: value}.
Json values_of(const Json& doc) {
    if (!problem(doc).empty()) return figures(doc);
    Json v = Json::object();
    for (const auto& [name, entry] : doc["figures"].items()) v[name] = entry["value"];
    return v;
}

}  // namespace

std::string problem(const Json& b) {
    const std::string what = " (docs/baselines.md)";
    if (!b.is_object()) return "is " + kind(b) + ", not a baseline" + what;
    if (!b.contains("figures") || !b["figures"].is_object())
        return "is not a baseline: it has no \"figures\" object" + what;
    if (b.contains("figure_patterns")) {
        bool strings = b["figure_patterns"].is_array();
        for (const Json& p : b["figure_patterns"]) strings = strings && p.is_string();
        if (!strings)
            return "is not a baseline: its \"figure_patterns\" are not an array of strings" + what;
    }
    for (const auto& [name, entry] : b["figures"].items()) {
        if (!entry.is_object() || !entry.contains("value") ||
            !(entry["value"].is_number() || entry["value"].is_string() ||
              entry["value"].is_boolean()))
            return "is not a baseline: figure '" + name + "' has no \"value\"" + what;
        if (entry.contains("tolerance") &&
            !(entry["tolerance"].is_number() && entry["tolerance"].get<double>() >= 0))
            return "is not a baseline: figure '" + name +
                   "' has a tolerance that is not a number >= 0" + what;
    }
    return "";
}

std::string run_problem(const Json& s) {
    if (!s.is_object()) return "is " + kind(s) + ", not a run's stats.json";
    if (!s.contains("status") || !s["status"].is_string() || !s.contains("simulated_cycles") ||
        !s["simulated_cycles"].is_number())
        return "is not a run's stats.json: it has no \"status\" and \"simulated_cycles\"";
    return "";
}

Json figures(const Json& s) {
    Json f;
    put(f, "status", s.value("status", Json()));
    for (const char* k : {"fps", "frame_period_cycles", "exit_fps", "bottleneck", "steady_state",
                          "frames_processed", "frames_in_flight", "matches", "simulated_cycles"})
        if (s.contains(k)) put(f, k, s[k]);
    if (s.contains("latency_cycles"))
        for (const char* k : {"p50", "p95", "p99", "max"})
            if (s["latency_cycles"].contains(k))
                put(f, std::string("latency_cycles.") + k, s["latency_cycles"][k]);
    if (s.contains("stages")) {
        for (const auto& [block, st] : s["stages"].items()) {
            for (const char* k : {"busy_cycles", "window_utilisation"})
                if (st.contains(k)) put(f, "stages." + block + "." + k, st[k]);
        }
    }
    if (s.contains("buffers"))
        for (const auto& [name, b] : s["buffers"].items())
            put(f, "buffers." + name + ".max", b["max"]);
    if (s.contains("drops")) numbers(f, "drops", s["drops"]);
    if (s.contains("ddr")) {
        const Json& d = s["ddr"];
        for (const char* k : {"bytes_read", "bytes_written", "busy_cycles", "utilisation"})
            if (d.contains(k)) put(f, std::string("ddr.") + k, d[k]);
        if (d.contains("device")) numbers(f, "ddr.device", d["device"]);
        if (d.contains("ports")) {
            for (const auto& [port, p] : d["ports"].items()) {
                for (const char* k : {"bytes_read", "bytes_written", "MBps"})
                    put(f, "ddr.ports." + port + "." + k, p[k]);
                for (const char* k : {"p50", "p99"})
                    if (p["latency_cycles"].contains(k))
                        put(f, "ddr.ports." + port + ".latency_cycles." + k,
                            p["latency_cycles"][k]);
            }
        }
    }
    if (s.contains("resources")) numbers(f, "resources", s["resources"]);
    // Feature counts over the run (stats.json's totals; older files only had them per frame).
    if (s.contains("features") && s["features"].is_object()) {
        f["features.L"] = s["features"].value("left", std::uint64_t{0});
        f["features.R"] = s["features"].value("right", std::uint64_t{0});
        f["features.dropped"] = s["features"].value("dropped", std::uint64_t{0});
    } else if (s.contains("frames")) {
        std::uint64_t left = 0, right = 0, dropped = 0;
        for (const Json& fr : s["frames"]) {
            left += fr.value("features_L", std::uint64_t{0});
            right += fr.value("features_R", std::uint64_t{0});
            dropped +=
                fr.value("dropped_L", std::uint64_t{0}) + fr.value("dropped_R", std::uint64_t{0});
        }
        f["features.L"] = left;
        f["features.R"] = right;
        f["features.dropped"] = dropped;
    }
    return f;
}

Json make(const Json& stats, const std::string& command) {
    Json b;
    b["comment"] =
        "binofeat-sim regression baseline: every figure with a relative tolerance (0: exact). "
        "Re-make it on purpose with --write-baseline when a change is meant to move a figure.";
    b["command"] = command;
    Json figs;
    const Json all = figures(stats);  // items() must not outlive it
    for (const auto& [name, v] : all.items()) figs[name] = {{"value", v}, {"tolerance", 0}};
    b["figures"] = figs;
    return b;
}

Json make(const Json& stats, const std::string& command,
          const std::vector<std::string>& figure_patterns,
          const std::vector<std::string>& tolerance_specs) {
    Json b = make(stats, command);
    if (!figure_patterns.empty()) {
        const Json& figs = b["figures"];
        std::vector<std::string> globs;
        for (const std::string& list : figure_patterns)
            for (const std::string& p : split_patterns(list)) globs.push_back(p);
        Json kept = Json::object();
        for (const std::string& p : globs) {
            bool any = false;
            for (const auto& [name, entry] : figs.items()) any = any || matches(p, name);
            if (!any)
                throw std::invalid_argument("--figures: '" + p + "' matches no figure " +
                                            kExampleFigures);
        }
        for (const auto& [name, entry] : figs.items())
            for (const std::string& p : globs)
                if (matches(p, name)) {
                    kept[name] = entry;
                    break;
                }
        Json chosen;
        chosen["comment"] =
            "binofeat-sim regression baseline of the figures its figure_patterns choose, each "
            "with a relative tolerance (0: exact); a run's other figures are not compared. "
            "Re-make it on purpose with --write-baseline when a change is meant to move a figure.";
        chosen["command"] = command;
        chosen["figure_patterns"] = globs;
        chosen["figures"] = kept;
        b = chosen;
    }
    Json& figs = b["figures"];
    for (const std::string& spec : tolerance_specs) {
        const std::size_t eq = spec.find('=');
        if (eq == std::string::npos)
            throw std::invalid_argument("--tolerance: '" + spec +
                                        "' is not PATTERN=REL (e.g. '*=0.01' or "
                                        "'latency_cycles.*=0.05')");
        const double tolerance = relative_tolerance(spec, spec.substr(eq + 1));
        for (const std::string& p : split_patterns(spec.substr(0, eq))) {
            if (p.empty())
                throw std::invalid_argument("--tolerance: '" + spec +
                                            "' has an empty pattern (e.g. '*=0.01')");
            bool any = false;
            for (auto& [name, entry] : figs.items()) {
                if (!matches(p, name)) continue;
                any = true;
                // Strings and booleans compare exactly whatever their tolerance says.
                if (entry["value"].is_number()) entry["tolerance"] = tolerance;
            }
            if (!any)
                throw std::invalid_argument(
                    "--tolerance: '" + spec + "': '" + p + "' matches no figure" +
                    (figure_patterns.empty() ? std::string(" ") + kExampleFigures
                                             : std::string(" that --figures keeps")));
        }
    }
    return b;
}

std::vector<Row> compare(const Json& baseline, const Json& stats) {
    if (!problem(baseline).empty())
        return {{"figures", "(a baseline)", "(not a baseline file)", "-", 0, false}};
    return rows_of(baseline["figures"], figures(stats), baseline["figures"], baseline, stats);
}

std::vector<Row> compare_runs(const Json& a, const Json& b) {
    return compare(make(a, ""), b);
}

std::vector<Row> compare_files(const Json& a, const Json& b) {
    const bool a_baseline = problem(a).empty(), b_baseline = problem(b).empty();
    const Json expected = a_baseline ? a["figures"] : make(a, "")["figures"];
    const Json tolerances = a_baseline ? a["figures"] : b_baseline ? b["figures"] : Json::object();
    return rows_of(expected, values_of(b), tolerances, a, b);
}

std::string table(const std::vector<Row>& rows, bool all) {
    std::size_t w = 6, we = 8, wa = 6, wc = 6;
    for (const Row& r : rows) {
        if (!all && r.ok) continue;
        w = std::max(w, r.name.size());
        we = std::max(we, r.expected.size());
        wa = std::max(wa, r.actual.size());
        wc = std::max(wc, r.change.size());
    }
    std::ostringstream os;
    bool any = false;
    for (const Row& r : rows) {
        if (!all && r.ok) continue;
        if (!any) {
            os << std::left << std::setw(static_cast<int>(w) + 2) << "figure"
               << std::setw(static_cast<int>(we) + 2) << "baseline"
               << std::setw(static_cast<int>(wa) + 2) << "actual" << std::right
               << std::setw(static_cast<int>(wc)) << "change" << std::left << "  "
               << "tolerance  verdict\n";
            any = true;
        }
        std::ostringstream tol;
        if (r.tolerance > 0) {
            tol << std::setprecision(3) << 100 * r.tolerance << " %";
        } else {
            tol << "exact";
        }
        os << std::left << std::setw(static_cast<int>(w) + 2) << r.name
           << std::setw(static_cast<int>(we) + 2) << r.expected
           << std::setw(static_cast<int>(wa) + 2) << r.actual << std::right
           << std::setw(static_cast<int>(wc)) << r.change << std::left << "  " << std::setw(11)
           << tol.str() << (r.ok ? "ok" : "MOVED") << '\n';
    }
    return os.str();
}

bool passed(const std::vector<Row>& rows) {
    for (const Row& r : rows)
        if (!r.ok) return false;
    return true;
}

}  // namespace binofeat::baseline
