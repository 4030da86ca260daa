// Helpers for the tests that run the project's programs: run one, read what it wrote.
#pragma once

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace binofeat::test {

inline std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

inline std::vector<std::string> lines(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

inline bool exists(const std::string& path) {
    struct stat st {};
    return stat(path.c_str(), &st) == 0;
}

// Runs `program args` with its standard output discarded and returns its exit status. With
// `err`, its standard error's first line, and a marker if there were more lines.
inline int run_program(const std::string& program, const std::string& args,
                       std::string* err = nullptr) {
    // One file per test process: tests run in parallel in the same directory.
    const std::string errfile = "program_stderr_" + std::to_string(getpid()) + ".txt";
    const int rc = std::system((program + " " + args + " >/dev/null 2>" + errfile).c_str());
    if (err) {
        std::ifstream in(errfile);
        std::string rest;
        std::getline(in, *err);
        if (std::getline(in, rest)) *err += "\n(more lines) " + rest;
    }
    return WEXITSTATUS(rc);
}

}  // namespace binofeat::test
