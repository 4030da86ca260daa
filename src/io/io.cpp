#include "io/io.hpp"

#include <fcntl.h>
#include <glob.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace binofeat {

std::vector<std::string> expand_globs(const std::vector<std::string>& args) {
    std::vector<std::string> out;
    for (const auto& a : args) {
        if (a.find_first_of("*?[") == std::string::npos) {
            out.push_back(a);
            continue;
        }
        glob_t g{};
        const int rc = ::glob(a.c_str(), 0, nullptr, &g);
        if (rc != 0) {
            globfree(&g);
            throw InputError("no file matches '" + a + "'");
        }
        for (std::size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
        globfree(&g);
    }
    return out;
}

void OutputDir::check_writable() const {
    if (mkdir(path_.c_str(), 0777) != 0 && errno != EEXIST) {
        throw InputError("cannot create output directory '" + path_ + "': " + std::strerror(errno));
    }
    struct stat st {};
    if (stat(path_.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
        throw InputError("output path '" + path_ + "' is not a directory");
    }
    if (access(path_.c_str(), W_OK) != 0) {
        throw InputError("output directory '" + path_ + "' is not writable");
    }
}

void OutputDir::write(const std::string& name, const std::string& content) const {
    check_writable();
    write_file_atomically(file(name), content);
}

const char* const kFeaturesCsvHeader = "frame,camera,x,y,scale,response,descriptor\n";
const char* const kMatchesCsvHeader = "frame,kind,x0,y0,x1,y1,distance\n";

namespace {

// The rows below are printf's "%d", "%c", "%s" and "%.9g" (std::to_chars with a precision is
// specified as printf in the C locale), without its format parsing.
struct Row {
    char buf[160];
    char* p = buf;
    void integer(int v) { p = std::to_chars(p, buf + sizeof buf, v).ptr; }
    void character(char c) { *p++ = c; }
    void text(const char* t) {
        while (*t) *p++ = *t++;
    }
    void general9(double v) {
        p = std::to_chars(p, buf + sizeof buf, v, std::chars_format::general, 9).ptr;
    }
    void hex(const Descriptor& d) {
        static const char digits[] = "0123456789abcdef";
        for (int i = 15; i >= 0; --i) *p++ = digits[(d.hi >> (4 * i)) & 0xF];
        for (int i = 15; i >= 0; --i) *p++ = digits[(d.lo >> (4 * i)) & 0xF];
    }
    void append_to(std::string& s) { s.append(buf, static_cast<std::size_t>(p - buf)); }
};

}  // namespace

void append_features_csv(std::string& s, const ImageFeatures& img) {
    for (const auto& f : img.features) {  // "%d,%c,%d,%d,%d,%.9g,%s\n"
        Row r;
        r.integer(img.frame);
        r.character(',');
        r.character(img.camera);
        for (const int v : {f.x, f.y, f.scale}) {
            r.character(',');
            r.integer(v);
        }
        r.character(',');
        r.general9(f.response);
        r.character(',');
        r.hex(f.descriptor);
        r.character('\n');
        r.append_to(s);
    }
}

void append_matches_csv(std::string& s, const std::vector<Match>& matches) {
    for (const auto& m : matches) {  // "%d,%s,%d,%d,%d,%d,%d\n"
        Row r;
        r.integer(m.frame);
        r.character(',');
        r.text(to_string(m.kind));
        for (const int v : {m.x0, m.y0, m.x1, m.y1, m.distance}) {
            r.character(',');
            r.integer(v);
        }
        r.character('\n');
        r.append_to(s);
    }
}

std::string features_csv(const std::vector<ImageFeatures>& images) {
    std::string s = kFeaturesCsvHeader;
    for (const auto& img : images) append_features_csv(s, img);
    return s;
}

std::string matches_csv(const std::vector<Match>& matches) {
    std::string s = kMatchesCsvHeader;
    append_matches_csv(s, matches);
    return s;
}

}  // namespace binofeat
