// binofeat-compare A B: the parameters that differ between two runs (their stats.json, or the
// folders holding them), then their figures, or a run's and a baseline's, side by side, the ones
// that moved listed with their change in %; the exit status is binofeat-sim --baseline's: 0 if
// every figure is within its tolerance, 4 if one moved, 2 if a file is not a run or a baseline
// or an option is wrong (docs/baselines.md).
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "baseline.hpp"
#include "cli.hpp"

namespace {

using binofeat::baseline::Json;

const char* kUsage =
    "usage: binofeat-compare [--all] [--figures PATTERNS]... [--tolerance PATTERN=REL]... A B\n"
    "A and B are runs (a binofeat-sim stats.json or the folder holding it) or baselines\n"
    "(binofeat-sim --write-baseline, docs/baselines.md). Prints the parameters that differ\n"
    "between the two runs' configurations (a baseline stores none: the command that made it is\n"
    "printed instead), then the figures that moved with their change in %, A's as the expected\n"
    "ones; the tolerances are A's if A is a baseline, else B's if B is one; two runs compare\n"
    "exactly. Only the figures a baseline's --figures chose are compared.\n"
    "  --all                   list every figure, not only the ones that moved\n"
    "  --figures PATTERNS      compare only the figures these comma-separated globs match\n"
    "                          (e.g. 'fps,latency_cycles.*'); repeatable\n"
    "  --tolerance PATTERN=REL a relative tolerance for the figures PATTERN matches (e.g.\n"
    "                          '*=0.01' for 1 %); repeatable, a later one overrides an earlier\n"
    "                          one; numbers only (strings compare exactly)\n"
    "  -h, --help              this text\n"
    "--figures and --tolerance make A, which must then be a run, a baseline as binofeat-sim\n"
    "--write-baseline with the same options would, and compare B with it.\n"
    "Exit status: 0 every figure within its tolerance, 4 a figure moved (as binofeat-sim\n"
    "--baseline), 2 a file that cannot be read or is not a run or a baseline, or a wrong\n"
    "option.\n";

Json load(const std::string& path) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0)
        throw std::runtime_error(
            "cannot read '" + path +
            "': " + (errno == ENOENT ? "no such file or folder" : std::strerror(errno)));
    std::string file = path;
    if (S_ISDIR(st.st_mode)) {
        file = path + "/stats.json";
        if (stat(file.c_str(), &st) != 0)
            throw std::runtime_error("'" + path + "' is a folder without stats.json, not a run");
    }
    if (!S_ISREG(st.st_mode)) throw std::runtime_error("'" + file + "' is not a file");
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read '" + file + "'");
    Json j;
    try {
        j = Json::parse(in);
    } catch (const std::exception&) {
        throw std::runtime_error("'" + file + "' is not JSON (neither a run nor a baseline)");
    }
    if (binofeat::baseline::run_problem(j).empty()) return j;
    const std::string not_baseline = binofeat::baseline::problem(j);
    if (not_baseline.empty()) return j;
    if (j.is_object() && j.contains("figures"))
        throw std::runtime_error("'" + file + "' " + not_baseline);
    if (j.is_object())
        throw std::runtime_error("'" + file +
                                 "' is neither a run's stats.json (no \"status\" and "
                                 "\"simulated_cycles\") nor a baseline (no \"figures\"; "
                                 "docs/baselines.md)");
    const std::string what = j.is_array()    ? "a JSON array"
                             : j.is_number() ? "a bare number"
                                             : "a JSON " + std::string(j.type_name());
    throw std::runtime_error("'" + file + "' is " + what +
                             ", neither a run's stats.json nor a baseline (docs/baselines.md)");
}

std::string value_text(const Json& v) {
    if (v.is_null()) return "(none)";
    return v.is_string() ? v.get<std::string>() : v.dump();
}

// What the two files' configurations say, as lines for the console: the parameters that differ
// between two runs ("  ethernet.rate_mbps  1000 -> 500"), or one line per file that has none (a
// baseline, with the command that made it; an older stats.json).
std::string parameters(const Json& a, const std::string& path_a, const Json& b,
                       const std::string& path_b) {
    std::ostringstream os;
    bool both = true;
    for (const auto& [doc, path] : {std::pair(&a, &path_a), std::pair(&b, &path_b)}) {
        if (binofeat::baseline::problem(*doc).empty()) {
            const std::string command = doc->value("command", std::string());
            os << "parameters: '" << *path << "' is a baseline and stores none; "
               << (command.empty() ? "it does not say what made it" : "made by: " + command)
               << '\n';
            both = false;
        } else if (!doc->contains("config") || !(*doc)["config"].is_object()) {
            os << "parameters: '" << *path
               << "' has no \"config\" (a stats.json of an older binofeat-sim)\n";
            both = false;
        }
    }
    if (!both) return os.str();
    const Json& ca = a["config"];
    const Json& cb = b["config"];
    std::vector<std::pair<std::string, std::string>> differ;  // name, "A -> B"
    for (const auto& [name, v] : ca.items())
        if (!cb.contains(name) || cb[name] != v)
            differ.emplace_back(
                name, value_text(v) + " -> " + value_text(cb.contains(name) ? cb[name] : Json()));
    for (const auto& [name, v] : cb.items())
        if (!ca.contains(name)) differ.emplace_back(name, "(none) -> " + value_text(v));
    if (differ.empty()) return "parameters: none differ\n";
    std::size_t width = 0;
    for (const auto& d : differ) width = std::max(width, d.first.size());
    os << "parameters that differ (A -> B):\n";
    for (const auto& [name, values] : differ)
        os << "  " << name << std::string(width - name.size() + 2, ' ') << values << '\n';
    return os.str();
}

}  // namespace

int main(int argc, char** argv) {
    const char* prog = "binofeat-compare";
    bool all = false;
    std::vector<std::string> paths, figure_patterns, tolerance_specs;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--all") {
            all = true;
        } else if (a == "--figures" || a == "--tolerance") {
            if (i + 1 == argc) return binofeat::cli::fail(prog, "option " + a + " needs a value");
            (a == "--figures" ? figure_patterns : tolerance_specs).push_back(argv[++i]);
        } else if (a == "--help" || a == "-h") {
            std::cout << kUsage;
            return 0;
        } else if (a.rfind("--", 0) == 0) {
            return binofeat::cli::fail(prog, "unknown option '" + a + "' (see --help)");
        } else {
            paths.push_back(a);
        }
    }
    try {
        if (paths.size() != 2) throw std::runtime_error("needs two runs or baselines (see --help)");
        const Json a = load(paths[0]), b = load(paths[1]);
        const std::string differ = parameters(a, paths[0], b, paths[1]);
        Json expected = a;
        if (!figure_patterns.empty() || !tolerance_specs.empty()) {
            if (binofeat::baseline::problem(a).empty())
                throw std::runtime_error(
                    "--figures and --tolerance make a baseline of A, which "
                    "must be a run; '" +
                    paths[0] + "' is a baseline already");
            expected = binofeat::baseline::make(a, "", figure_patterns, tolerance_specs);
        }
        const auto rows = binofeat::baseline::compare_files(expected, b);
        const std::string t = binofeat::baseline::table(rows, all);
        const bool exact = !binofeat::baseline::problem(expected).empty() &&
                           !binofeat::baseline::problem(b).empty();
        std::cout << differ << '\n'
                  << (!t.empty() ? t
                      : exact    ? "no figure differs\n"
                                 : "every figure within its tolerance\n");
        return binofeat::baseline::passed(rows) ? 0 : binofeat::baseline::kExitMoved;
    } catch (const std::exception& e) {
        return binofeat::cli::fail(prog, e.what());
    }
}
