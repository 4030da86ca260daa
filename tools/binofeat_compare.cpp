// binofeat-compare A B: the figures of two runs (their stats.json, or the folders holding them)
// side by side, the ones that differ listed; exit status 0 if none differs, 1 otherwise,
// 2 if a file cannot be read.
#include <sys/stat.h>

#include <fstream>
#include <iostream>

#include "baseline.hpp"
#include "cli.hpp"

namespace {

binofeat::baseline::Json load(const std::string& path) {
    struct stat st {};
    const std::string file =
        stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode) ? path + "/stats.json" : path;
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read '" + file + "'");
    try {
        return binofeat::baseline::Json::parse(in);
    } catch (const std::exception&) {
        throw std::runtime_error("'" + file + "' is not JSON");
    }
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
            std::cout
                << "usage: binofeat-compare [--all] A B   (stats.json files or run folders)\n";
            return 0;
        } else {
            paths.push_back(a);
        }
    }
    try {
        if (paths.size() != 2) throw std::runtime_error("needs two runs (see --help)");
        const auto rows = binofeat::baseline::compare_runs(load(paths[0]), load(paths[1]));
        const std::string t = binofeat::baseline::table(rows, all);
        std::cout << (t.empty() ? "no figure differs\n" : t);
        return binofeat::baseline::passed(rows) ? 0 : 1;
    } catch (const std::exception& e) {
        return binofeat::cli::fail(prog, e.what());
    }
}
