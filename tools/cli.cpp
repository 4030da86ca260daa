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

std::string printable(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    auto escape = [&out](unsigned char c) {
        char code[8];
        std::snprintf(code, sizeof code, "\\x%02x", c);
        out += code;
    };
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c < 0x80) {
            if (c < 0x20 || c == 0x7f) {
                escape(c);
            } else {
                out += static_cast<char>(c);
            }
            ++i;
            continue;
        }
        // A well-formed UTF-8 sequence (a file name in another script) stays as it is.
        const std::size_t n = c >= 0xf0 && c < 0xf5 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 ? 2 : 0;
        bool whole = n > 0 && i + n <= text.size();
        for (std::size_t k = 1; whole && k < n; ++k)
            whole = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
        if (whole) {
            out.append(text, i, n);
            i += n;
        } else {
            escape(c);
            ++i;
        }
    }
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
    std::fprintf(stderr, "%s: error: %s\n", program, printable(m).c_str());
    return 2;
}

}  // namespace binofeat::cli
