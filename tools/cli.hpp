// Small shared command-line helpers for the programs: list-valued options and one-line errors.
#pragma once

#include <string>
#include <vector>

namespace binofeat::cli {

// Argument cursor: options take the next argument, list options take every argument up to the
// next one that starts with "--".
class Args {
  public:
    Args(int argc, char** argv) : args_(argv + 1, argv + argc) {}
    bool done() const { return pos_ >= args_.size(); }
    std::string next_option() { return args_[pos_++]; }
    std::string value(const std::string& option);
    std::vector<std::string> values(const std::string& option);

  private:
    std::vector<std::string> args_;
    std::size_t pos_ = 0;
};

// `text` with every control byte and every byte that is not part of well-formed UTF-8 written as
// \xNN, so that it prints as one line whatever it holds.
std::string printable(const std::string& text);

// Prints "PROGRAM: error: MESSAGE" on stderr (its first line, made printable) and returns the
// exit code to use.
int fail(const char* program, const std::string& message);

}  // namespace binofeat::cli
