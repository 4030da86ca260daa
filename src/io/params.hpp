// A table of described parameters: name, default, unit, range and meaning, bound to the fields of
// typed config structs. Both programs use it for --set key=value, --list-params, config files and
// the "effective configuration" they write out.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace binofeat {

// The Levenshtein distance between two names (insertions, deletions, substitutions): what
// "did you mean" suggestions are ranked by (parameters here, sweep figures in binofeat-explore).
std::size_t edit_distance(const std::string& a, const std::string& b);

// Raised for any bad parameter; the message is one line and names the parameter.
class ParamError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

class ParamTable {
  public:
    using Field = std::variant<int*, std::int64_t*, double*, bool*, std::string*>;

    struct Entry {
        std::string name;
        Field field;
        double min = 0;
        double max = 0;
        std::vector<std::string> choices;  // for string fields
        std::string unit;
        std::string help;
        std::string default_text;  // value when the table was built
        bool path = false;         // a file name: relative to the config file that sets it
    };

    void add(const std::string& name, int* field, double min, double max, std::string unit,
             std::string help);
    void add(const std::string& name, std::int64_t* field, double min, double max, std::string unit,
             std::string help);
    void add(const std::string& name, double* field, double min, double max, std::string unit,
             std::string help);
    void add(const std::string& name, bool* field, std::string help);
    void add(const std::string& name, std::string* field, std::vector<std::string> choices,
             std::string help);
    // A file name. Set from a config file, a relative name is taken relative to that file's
    // folder; to_config() writes it absolute.
    void add_path(const std::string& name, std::string* field, std::string help);

    // Sets one parameter from text; throws ParamError naming the key on any problem.
    void set(const std::string& key, const std::string& value);
    // "key=value"
    void set_assignment(const std::string& assignment);
    // A file of "key = value" lines; '#' starts a comment; a key may appear once. Throws
    // ParamError with file:line.
    void load_file(const std::string& path);

    // Another name for a parameter, or, with both names ending in '.', for every parameter of a
    // section: alias("me.", "match_executor.") lets 'me.cores' stand for 'match_executor.cores'.
    // A parameter's own alias goes before its section's. --list-params shows the aliases;
    // to_config() and to_json() write the names.
    void alias(const std::string& other, const std::string& name);
    // The parameter name `key` stands for: itself, or what its alias names.
    std::string resolve(const std::string& key) const;
    // The other names that stand for parameter `name`, in the order the aliases were made.
    std::vector<std::string> aliases_of(const std::string& name) const;

    bool has(const std::string& key) const { return find(key) != nullptr; }
    // The parameter whose name is closest to `key` by edit distance, if it is close (a typo,
    // not another parameter): "" otherwise. set() names it for an unknown key.
    std::string nearest(const std::string& key) const;
    std::string value_text(const Entry& e) const;
    // Whether the value is a JSON number or bool (true) or a string (false).
    static bool is_numeric(const Entry& e);
    const std::vector<Entry>& entries() const { return entries_; }

    // One line per parameter: name, current value, unit, meaning (and the default where the
    // value differs from it).
    std::string describe() const;
    // Every parameter as a "key = value" line: a config file that sets exactly these values.
    std::string to_config() const;
    // {"name": value, ...} with the current values.
    std::string to_json(int indent) const;

  private:
    const Entry* find(const std::string& key) const;
    void push(Entry e);
    std::vector<Entry> entries_;
    std::vector<std::pair<std::string, std::string>> aliases_;  // other name -> name
};

// Minimal JSON string escaping for the writers.
std::string json_escape(const std::string& s);

}  // namespace binofeat
