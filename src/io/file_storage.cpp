#include "io/file_storage.hpp"

#include <exception>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>

namespace binofeat {

namespace {

std::string one_line(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

bool starts_with(const std::string& s, std::size_t at, const char* prefix) {
    return s.compare(at, std::char_traits<char>::length(prefix), prefix) == 0;
}

// The text OpenCV would parse: `source` itself in memory, else the file's bytes ("" if they
// cannot be read: OpenCV then says so).
std::string text_of(const std::string& source, int flags) {
    if (flags & cv::FileStorage::MEMORY) return source;
    std::ifstream in(source, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

std::string yaml_structure_problem(const std::string& text) {
    std::size_t at = starts_with(text, 0, "\xEF\xBB\xBF") ? 3 : 0;
    if (!starts_with(text, at, "%YAML")) return "";
    bool first_item = true;
    bool document_started = false;
    for (int line = 1; at < text.size(); ++line) {
        std::size_t end = text.find_first_of("\r\n", at);
        if (end == std::string::npos) end = text.size();
        const std::size_t next = end + (text.compare(end, 2, "\r\n") == 0 ? 2 : 1);
        const std::size_t content = text.find_first_not_of(' ', at);
        const std::string where = "line " + std::to_string(line) + ": ";
        if (content >= end || text[content] == '#' || text[content] == '%') {
            at = next;
            continue;
        }
        if (starts_with(text, content, "...")) {
            return where + "'...' ends a YAML document early; one document is read, to its end";
        }
        if (starts_with(text, content, "---")) {
            const std::size_t after = text.find_first_not_of(' ', content + 3);
            if (!first_item || document_started) {
                return where + "a second YAML document; one document is read";
            }
            if (content != at || (after < end && text[after] != '#')) {
                return where + "'---' must stand alone in column 0";
            }
            document_started = true;
        } else {
            if (first_item && content != at) {
                return where + "the top level must start in column 0";
            }
            first_item = false;
        }
        at = next;
    }
    return "";
}

StorageOpen open_file_storage(cv::FileStorage& fs, const std::string& source, int flags) {
    StorageOpen result;
    const bool reading = (flags & (cv::FileStorage::WRITE | cv::FileStorage::APPEND)) == 0;
    if (reading) {
        const std::string text = text_of(source, flags);
        std::string problem;
        // OpenCV's parsers read C strings: a NUL byte inside the text crashed its XML parser
        // (found by fuzz_calibration). The formats are text.
        if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
            problem = "byte " + std::to_string(nul) + " is NUL: not a text file (YAML, XML, JSON)";
        } else {
            problem = yaml_structure_problem(text);
        }
        if (!problem.empty()) {
            result.problem = "cannot parse file (" + problem + ")";
            return result;
        }
    }
    try {
        result.opened = fs.open(source, flags);
    } catch (const cv::Exception& e) {
        result.problem = "cannot parse file (" + one_line(e.err) + ")";
    } catch (const std::exception& e) {
        result.problem = "cannot parse file (" + one_line(e.what()) + ")";
    }
    if (!result.problem.empty()) result.opened = false;
    return result;
}

}  // namespace binofeat
