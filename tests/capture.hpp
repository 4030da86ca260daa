// What a piece of code writes to the process's standard error (file descriptor 2), for tests that
// check a library prints nothing of its own.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace binofeat::test {

inline std::string stderr_of(const std::function<void()>& f) {
    char path[] = "/tmp/binofeat_stderr_XXXXXX";
    const int sink = mkstemp(path);
    std::fflush(stderr);
    const int saved = dup(2);
    dup2(sink, 2);
    close(sink);
    auto restore = [saved] {
        std::fflush(stderr);
        dup2(saved, 2);
        close(saved);
    };
    try {
        f();
    } catch (...) {
        restore();
        std::remove(path);
        throw;
    }
    restore();
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    std::remove(path);
    return ss.str();
}

}  // namespace binofeat::test
