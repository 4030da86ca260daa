#include "cli.hpp"

#include <cstdio>

#include "io/params.hpp"

namespace binofeat::cli {

std::string Args::value(const std::string& option) {
    if (done()) throw ParamError("option " + option + " needs a value");
    return args_[pos_++];
}

std::vector<std::string> Args::values(const std::string& option) {
    std::vector<std::string> out;
    while (!done() && args_[pos_].rfind("--", 0) != 0) out.push_back(args_[pos_++]);
    if (out.empty()) throw ParamError("option " + option + " needs at least one value");
    return out;
}

int fail(const char* program, const std::string& message) {
    // One line: an exception that left a SystemC process comes wrapped in the kernel's report
    // ("Error: (E549) uncaught exception: WHAT\nIn file: ...\nIn process: ..."); WHAT is the
    // message.
    std::string m = message.substr(0, message.find('\n'));
    const std::string wrapped = "uncaught exception: ";
    if (const auto at = m.find(wrapped); m.rfind("Error: (E", 0) == 0 && at != std::string::npos)
        m = m.substr(at + wrapped.size());
    std::fprintf(stderr, "%s: error: %s\n", program, m.c_str());
    return 2;
}

}  // namespace binofeat::cli
