#include "io/io.hpp"

#include <glob.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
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
    const std::string final_path = file(name);
    const std::string tmp = path_ + "/." + name + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out.write(content.data(), static_cast<std::streamsize>(content.size()));
        if (!out) {
            std::remove(tmp.c_str());
            throw InputError("cannot write '" + final_path + "'");
        }
    }
    if (std::rename(tmp.c_str(), final_path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw InputError("cannot write '" + final_path + "': " + std::strerror(errno));
    }
}

const char* const kFeaturesCsvHeader = "frame,camera,x,y,scale,response,descriptor\n";
const char* const kMatchesCsvHeader = "frame,kind,x0,y0,x1,y1,distance\n";

void append_features_csv(std::string& s, const ImageFeatures& img) {
    char buf[160];
    for (const auto& f : img.features) {
        std::snprintf(buf, sizeof buf, "%d,%c,%d,%d,%d,%.9g,%s\n", img.frame, img.camera, f.x, f.y,
                      f.scale, f.response, f.descriptor.hex().c_str());
        s += buf;
    }
}

void append_matches_csv(std::string& s, const std::vector<Match>& matches) {
    char buf[96];
    for (const auto& m : matches) {
        std::snprintf(buf, sizeof buf, "%d,%s,%d,%d,%d,%d,%d\n", m.frame, to_string(m.kind), m.x0,
                      m.y0, m.x1, m.y1, m.distance);
        s += buf;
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
