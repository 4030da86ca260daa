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
        // The program's lines; a sanitized build's runtime may add its own (SystemC's coroutine
        // stacks make ASan warn when an exception is thrown after the simulation ran).
        std::ifstream in(errfile);
        std::vector<std::string> own;
        for (std::string l; std::getline(in, l);) {
            const bool asan =
                (l.rfind("==", 0) == 0 && l.find("ASan is ignoring") != std::string::npos) ||
                l == "False positive error reports may follow" ||
                l.rfind("For details see https://github.com/google/sanitizers", 0) == 0;
            if (!asan) own.push_back(l);
        }
        *err = own.empty() ? "" : own[0];
        if (own.size() > 1) *err += "\n(more lines) " + own[1];
    }
    return WEXITSTATUS(rc);
}

}  // namespace binofeat::test
