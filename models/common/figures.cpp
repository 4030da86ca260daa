#include "figures.hpp"

#include <algorithm>
#include <iomanip>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace binofeat::model {

namespace {

// A path pattern as a regular expression over concrete paths: `<name>` matches one or more
// keys (a key may hold dots itself: "capture_L.fifo"), `[]` an array's elements.
std::regex expression_of(const std::string& pattern) {
    std::string expression;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        const char c = pattern[i];
        if (c == '<') {
            const std::size_t close = pattern.find('>', i);
            expression += "[^\\[\\]]+?";
            i = close == std::string::npos ? pattern.size() : close;
        } else if (std::string("\\^$.|?*+()[]{}").find(c) != std::string::npos) {
            expression += '\\';
            expression += c;
        } else {
            expression += c;
        }
    }
    return std::regex(expression, std::regex::optimize);
}

void leaves(const nlohmann::json& value, const std::string& path, std::vector<std::string>& out) {
    if (value.is_object() && !value.empty()) {
        for (const auto& [key, child] : value.items())
            leaves(child, path.empty() ? key : path + "." + key, out);
    } else if (value.is_array() && !value.empty()) {
        // One element stands for all: the arrays hold records of one shape, or plain values.
        bool records = false;
        for (const auto& element : value) records = records || element.is_structured();
        if (!records) {
            out.push_back(path + "[]");
            return;
        }
        std::vector<std::string> seen;
        for (const auto& element : value) leaves(element, path + "[]", seen);
        std::sort(seen.begin(), seen.end());
        seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
        out.insert(out.end(), seen.begin(), seen.end());
    } else if (value.is_array()) {
        out.push_back(path + "[]");  // an empty array
    } else if (value.is_object()) {
        out.push_back(path + "{}");  // an empty object
    } else {
        out.push_back(path);
    }
}

}  // namespace

void FigureRegistry::add(const std::string& path, const std::string& unit,
                         const std::string& description, const std::string& block) {
    for (const Figure& f : figures_)
        if (f.path == path) throw std::logic_error("figure described twice: " + path);
    figures_.push_back({path, unit, description, block});
    patterns_.push_back(expression_of(path));
}

void FigureRegistry::add_distribution(const std::string& path, const std::string& unit,
                                      const std::string& description, const std::string& block) {
    add(path + ".samples", "", description + ": how many values", block);
    for (const char* statistic : {"min", "mean", "stdev", "p50", "p95", "p99", "max"})
        add(path + "." + statistic, unit, description + ": " + statistic, block);
    add(path + ".histogram.edges[]", unit, description + ": the histogram's bin edges", block);
    add(path + ".histogram.counts[]", "", description + ": values per histogram bin", block);
}

void FigureRegistry::add_buffer(const std::string& path, const std::string& unit,
                                const std::string& description, const std::string& block) {
    add(path + ".capacity", unit, description + ": capacity", block);
    add(path + ".max", unit, description + ": the highest fill level", block);
    add(path + ".mean", unit, description + ": the time-weighted mean fill level", block);
}

const Figure* FigureRegistry::find(const std::string& path) const {
    for (std::size_t i = 0; i < figures_.size(); ++i)
        if (figures_[i].path == path || std::regex_match(path, patterns_[i])) return &figures_[i];
    return nullptr;
}

std::vector<std::string> FigureRegistry::undescribed(const nlohmann::json& stats,
                                                     const std::vector<std::string>& skip) const {
    std::vector<std::string> paths, out;
    for (const auto& [key, value] : stats.items()) {
        if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
        leaves(value, key, paths);
    }
    for (const std::string& p : paths)
        if (find(p) == nullptr) out.push_back(p);
    return out;
}

std::string FigureRegistry::describe() const {
    std::size_t path_width = 0, unit_width = 0, block_width = 0;
    for (const Figure& f : figures_) {
        path_width = std::max(path_width, f.path.size());
        unit_width = std::max(unit_width, f.unit.size());
        block_width = std::max(block_width, f.block.size());
    }
    std::ostringstream os;
    for (const Figure& f : figures_) {
        os << std::left << std::setw(static_cast<int>(path_width) + 2) << f.path
           << std::setw(static_cast<int>(unit_width) + 2) << (f.unit.empty() ? "-" : f.unit)
           << std::setw(static_cast<int>(block_width) + 2) << f.block << f.description << '\n';
    }
    return os.str();
}

nlohmann::ordered_json FigureRegistry::schema() const {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const Figure& f : figures_)
        list.push_back({{"path", f.path},
                        {"unit", f.unit},
                        {"description", f.description},
                        {"block", f.block}});
    return {{"figures", list}};
}

}  // namespace binofeat::model
