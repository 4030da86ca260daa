// binofeat-compare A B: the figures of two runs (their stats.json, or the folders holding them)
// or of a run and a baseline side by side, the ones that moved listed; the exit status is
// binofeat-sim --baseline's: 0 if every figure is within its tolerance, 4 if one moved, 2 if a
// file is not a run or a baseline (docs/baselines.md).
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>

#include "baseline.hpp"
#include "cli.hpp"

namespace {

using binofeat::baseline::Json;

const char* kUsage =
    "usage: binofeat-compare [--all] A B\n"
    "A and B are runs (a binofeat-sim stats.json or the folder holding it) or baselines\n"
    "(binofeat-sim --write-baseline, docs/baselines.md). Prints the figures that differ (every\n"
    "figure with --all), A's as the expected ones; the tolerances are A's if A is a baseline,\n"
    "else B's if B is one; two runs compare exactly.\n"
    "Exit status: 0 every figure within its tolerance, 4 a figure moved (as binofeat-sim\n"
    "--baseline), 2 a file that cannot be read or is not a run or a baseline.\n";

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

}  // namespace

int main(int argc, char** argv) {
    const char* prog = "binofeat-compare";
    bool all = false;
    std::vector<std::string> paths;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--all") {
            all = true;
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
        const auto rows = binofeat::baseline::compare_files(a, b);
        const std::string t = binofeat::baseline::table(rows, all);
        const bool exact =
            !binofeat::baseline::problem(a).empty() && !binofeat::baseline::problem(b).empty();
        std::cout << (!t.empty() ? t
                      : exact    ? "no figure differs\n"
                                 : "every figure within its tolerance\n");
        return binofeat::baseline::passed(rows) ? 0 : binofeat::baseline::kExitMoved;
    } catch (const std::exception& e) {
        return binofeat::cli::fail(prog, e.what());
    }
}
