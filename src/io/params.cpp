#include "io/params.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

namespace binofeat {
namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

// The shortest of 10 to 17 significant digits that reads back as the same number.
std::string format_number(double v) {
    std::string text;
    for (int digits = 10; digits <= 17; ++digits) {
        std::ostringstream os;
        os << std::setprecision(digits) << v;
        text = os.str();
        if (std::strtod(text.c_str(), nullptr) == v) break;
    }
    return text;
}

double parse_number(const std::string& key, const std::string& text) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v)) {
        throw ParamError("parameter '" + key + "': '" + text + "' is not a number");
    }
    return v;
}

}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::string ParamTable::nearest(const std::string& key) const {
    // Close means at most one edit per four characters of the key (one at least, three at
    // most): 'me.core' finds 'me.cores', 'ddr.beat' does not find 'ddr.beat_bytes'.
    const std::size_t allowed = std::clamp<std::size_t>(key.size() / 4, 1, 3);
    std::string best;
    std::size_t best_distance = allowed + 1;
    // The names and their aliases: a misspelt alias finds the alias ('me.core', 'me.cores').
    std::vector<std::string> names;
    for (const auto& e : entries_) {
        names.push_back(e.name);
        for (std::string& a : aliases_of(e.name)) names.push_back(std::move(a));
    }
    for (const std::string& name : names) {
        // Lengths further apart than the edits allowed cannot be close (and a long garbage key
        // is not compared in full with every name).
        const std::size_t apart =
            key.size() > name.size() ? key.size() - name.size() : name.size() - key.size();
        if (apart > allowed) continue;
        const std::size_t d = edit_distance(key, name);
        if (d < best_distance) {
            best_distance = d;
            best = name;
        }
    }
    return best;
}

void ParamTable::push(Entry e) {
    for (const auto& other : entries_) {
        if (other.name == e.name) throw std::logic_error("duplicate parameter " + e.name);
    }
    e.default_text = value_text(e);
    entries_.push_back(std::move(e));
}

void ParamTable::add(const std::string& name, int* field, double min, double max, std::string unit,
                     std::string help) {
    push({name, field, min, max, {}, std::move(unit), std::move(help), {}});
}

void ParamTable::add(const std::string& name, std::int64_t* field, double min, double max,
                     std::string unit, std::string help) {
    push({name, field, min, max, {}, std::move(unit), std::move(help), {}});
}

void ParamTable::add(const std::string& name, double* field, double min, double max,
                     std::string unit, std::string help) {
    push({name, field, min, max, {}, std::move(unit), std::move(help), {}});
}

void ParamTable::add(const std::string& name, bool* field, std::string help) {
    push({name, field, 0, 1, {}, "bool", std::move(help), {}});
}

void ParamTable::add(const std::string& name, std::string* field, std::vector<std::string> choices,
                     std::string help) {
    const std::string unit = choices.empty() ? "text" : "choice";
    push({name, field, 0, 0, std::move(choices), unit, std::move(help), {}});
}

void ParamTable::add_path(const std::string& name, std::string* field, std::string help) {
    Entry e{name, field, 0, 0, {}, "file", std::move(help), {}};
    e.path = true;
    push(std::move(e));
}

void ParamTable::alias(const std::string& other, const std::string& name) {
    if (other.empty() || name.empty() || (other.back() == '.') != (name.back() == '.'))
        throw std::logic_error("alias '" + other + "' -> '" + name +
                               "': not two names or sections");
    aliases_.emplace_back(other, name);
}

std::string ParamTable::resolve(const std::string& key) const {
    for (const auto& [other, name] : aliases_) {
        if (other.back() != '.' && key == other) return name;
    }
    for (const auto& [other, name] : aliases_) {
        if (other.back() == '.' && key.compare(0, other.size(), other) == 0)
            return name + key.substr(other.size());
    }
    return key;
}

std::vector<std::string> ParamTable::aliases_of(const std::string& name) const {
    std::vector<std::string> out;
    for (const auto& [other, target] : aliases_) {
        std::string spelled;
        if (other.back() != '.' && target == name) {
            spelled = other;
        } else if (other.back() == '.' && name.compare(0, target.size(), target) == 0) {
            spelled = other + name.substr(target.size());
        }
        // A section alias stands for a name only where no parameter alias took that spelling.
        if (!spelled.empty() && resolve(spelled) == name) out.push_back(spelled);
    }
    return out;
}

const ParamTable::Entry* ParamTable::find(const std::string& key) const {
    const std::string name = resolve(key);
    for (const auto& e : entries_) {
        if (e.name == name) return &e;
    }
    return nullptr;
}

void ParamTable::set(const std::string& key, const std::string& raw) {
    const Entry* e = find(key);
    if (e == nullptr) {
        const std::string near = nearest(key);
        throw ParamError("unknown parameter '" + key + "' (" +
                         (near.empty() ? "see --list-params" : "did you mean '" + near + "'?") +
                         ")");
    }
    const std::string text = trim(raw);
    auto check_range = [&](double v) {
        if (v < e->min || v > e->max) {
            throw ParamError("parameter '" + key + "' = " + text + " is out of range [" +
                             format_number(e->min) + ", " + format_number(e->max) + "]");
        }
    };
    auto integral = [&](double v) {
        // Integers are written in decimal digits (no 0x.., 1e3 or 5.0).
        const bool digits =
            !text.empty() &&
            text.find_first_not_of("0123456789", text[0] == '-' || text[0] == '+') ==
                std::string::npos &&
            text.size() > (text[0] == '-' || text[0] == '+' ? 1u : 0u);
        if (!digits || v != std::floor(v)) {
            throw ParamError("parameter '" + key + "' needs an integer, got '" + text + "'");
        }
        check_range(v);
        return v;
    };
    std::visit(
        [&](auto* f) {
            using T = std::remove_pointer_t<decltype(f)>;
            if constexpr (std::is_same_v<T, bool>) {
                if (text == "1" || text == "true" || text == "on" || text == "yes") {
                    *f = true;
                } else if (text == "0" || text == "false" || text == "off" || text == "no") {
                    *f = false;
                } else {
                    throw ParamError("parameter '" + key + "' needs true or false, got '" + text +
                                     "'");
                }
            } else if constexpr (std::is_same_v<T, std::string>) {
                bool ok = e->choices.empty();
                for (const auto& c : e->choices) ok = ok || c == text;
                if (!ok) {
                    std::string list;
                    for (const auto& c : e->choices) list += (list.empty() ? "" : "|") + c;
                    throw ParamError("parameter '" + key + "' must be one of " + list + ", got '" +
                                     text + "'");
                }
                *f = text;
            } else if constexpr (std::is_same_v<T, double>) {
                const double v = parse_number(key, text);
                check_range(v);
                *f = v;
            } else {
                *f = static_cast<T>(integral(parse_number(key, text)));
            }
        },
        e->field);
}

void ParamTable::set_assignment(const std::string& assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos) {
        throw ParamError("--set expects key=value, got '" + assignment + "'");
    }
    set(trim(assignment.substr(0, eq)), assignment.substr(eq + 1));
}

namespace {
std::string folder_of(const std::string& file) {
    const auto slash = file.rfind('/');
    return slash == std::string::npos ? "" : file.substr(0, slash + 1);
}
}  // namespace

void ParamTable::load_file(const std::string& path) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
        throw ParamError("config file '" + path + "' is not a readable file");
    std::ifstream in(path);
    if (!in) throw ParamError("cannot read config file '" + path + "'");
    std::string line;
    int number = 0;
    std::map<std::string, int> seen;  // key -> line
    while (std::getline(in, line)) {
        ++number;
        // A binary file (or one in another encoding's control bytes) is not read as settings:
        // one line that says where, without echoing the bytes.
        for (std::size_t i = 0; i < line.size(); ++i) {
            const auto c = static_cast<unsigned char>(line[i]);
            if ((c < 0x20 && c != '\t' && !(c == '\r' && i + 1 == line.size())) || c == 0x7f) {
                char code[8];
                std::snprintf(code, sizeof code, "0x%02x", c);
                throw ParamError(path + ":" + std::to_string(number) +
                                 ": not a text line (control byte " + code + " at column " +
                                 std::to_string(i + 1) + "); is this a config file?");
            }
        }
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        line = trim(line);
        if (line.empty()) continue;
        try {
            const auto eq = line.find('=');
            const Entry* e = eq == std::string::npos ? nullptr : find(trim(line.substr(0, eq)));
            if (e != nullptr && !seen.emplace(e->name, number).second)
                throw ParamError("'" + e->name + "' is set twice (first on line " +
                                 std::to_string(seen[e->name]) + ")");
            std::string value = eq == std::string::npos ? "" : trim(line.substr(eq + 1));
            if (e != nullptr && e->path && !value.empty() && value[0] != '/')
                value = folder_of(path) + value;
            if (e != nullptr) {
                set(e->name, value);
            } else {
                set_assignment(line);
            }
        } catch (const ParamError& err) {
            throw ParamError(path + ":" + std::to_string(number) + ": " + err.what());
        }
    }
}

std::string ParamTable::value_text(const Entry& e) const {
    return std::visit(
        [](auto* f) -> std::string {
            using T = std::remove_pointer_t<decltype(f)>;
            if constexpr (std::is_same_v<T, bool>) {
                return *f ? "true" : "false";
            } else if constexpr (std::is_same_v<T, std::string>) {
                return *f;
            } else if constexpr (std::is_same_v<T, double>) {
                return format_number(*f);
            } else {
                return std::to_string(*f);
            }
        },
        e.field);
}

bool ParamTable::is_numeric(const Entry& e) {
    return !std::holds_alternative<std::string*>(e.field);
}

std::string ParamTable::describe() const {
    std::ostringstream os;
    std::size_t width = 0;
    for (const auto& e : entries_) width = std::max(width, e.name.size());
    for (const auto& e : entries_) {
        const std::string value = value_text(e);
        os << std::left << std::setw(static_cast<int>(width) + 2) << e.name << std::setw(12)
           << (value.empty() ? "\"\"" : value) << std::setw(10) << e.unit << e.help;
        if (!e.choices.empty()) {
            std::string list;
            for (const auto& c : e.choices) list += (list.empty() ? "" : "|") + c;
            os << " (" << list << ")";
        } else if (is_numeric(e) && e.unit != "bool") {
            os << " [" << format_number(e.min) << ", " << format_number(e.max) << "]";
        }
        if (value != e.default_text)
            os << " {default " << (e.default_text.empty() ? "\"\"" : e.default_text) << "}";
        const std::vector<std::string> others = aliases_of(e.name);
        for (std::size_t i = 0; i < others.size(); ++i)
            os << (i ? ", " : " {also ") << others[i] << (i + 1 == others.size() ? "}" : "");
        os << '\n';
    }
    return os.str();
}

std::string ParamTable::to_config() const {
    std::ostringstream os;
    std::size_t width = 0;
    for (const auto& e : entries_) width = std::max(width, e.name.size());
    for (const auto& e : entries_) {
        std::string value = value_text(e);
        if (e.path && !value.empty() && value[0] != '/') {
            char* abs = realpath(value.c_str(), nullptr);
            if (abs != nullptr) {
                value = abs;
                std::free(abs);
            }
        }
        os << std::left << std::setw(static_cast<int>(width)) << e.name << " = " << value << '\n';
    }
    return os.str();
}

std::string ParamTable::to_json(int indent) const {
    const std::string pad(static_cast<std::size_t>(indent), ' ');
    std::ostringstream os;
    os << "{";
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        const auto& e = entries_[i];
        os << (i ? "," : "") << "\n" << pad << "  \"" << json_escape(e.name) << "\": ";
        if (is_numeric(e)) {
            os << value_text(e);
        } else {
            os << '"' << json_escape(value_text(e)) << '"';
        }
    }
    os << "\n" << pad << "}";
    return os.str();
}

std::string json_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += c;
        }
    }
    return out;
}

}  // namespace binofeat
