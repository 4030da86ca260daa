// File input and output shared by the programs: images in (image_io.hpp), CSV / JSON out. Output
// files are written to a temporary name and renamed, so a failed run never leaves a half-written
// file.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "algorithm/feature.hpp"
#include "algorithm/image.hpp"
#include "algorithm/match.hpp"
#include "io/files.hpp"     // InputError, PendingFile, write_file_atomically
#include "io/image_io.hpp"  // load_grey, decode_grey

namespace binofeat {

// Expands shell-style patterns ('*', '?') in each argument; a plain path is kept as it is.
std::vector<std::string> expand_globs(const std::vector<std::string>& args);

// A destination directory; created on first write.
class OutputDir {
  public:
    explicit OutputDir(std::string path) : path_(std::move(path)) {}
    // Writes `content` to DIR/name via a temporary file and an atomic rename.
    void write(const std::string& name, const std::string& content) const;
    std::string file(const std::string& name) const { return path_ + "/" + name; }
    const std::string& path() const { return path_; }
    // Checks now that the directory can be created and written, before any work is done.
    void check_writable() const;

  private:
    std::string path_;
};

// One image's features in the order the hardware emits them.
struct ImageFeatures {
    int frame = 0;
    char camera = 'L';
    std::vector<Feature> features;
    std::size_t dropped = 0;  // records the section could not hold
};

std::string features_csv(const std::vector<ImageFeatures>& images);
std::string matches_csv(const std::vector<Match>& matches);
// The same files written piece by piece: the header line, then rows appended.
extern const char* const kFeaturesCsvHeader;
extern const char* const kMatchesCsvHeader;
void append_features_csv(std::string& out, const ImageFeatures& image);
void append_matches_csv(std::string& out, const std::vector<Match>& matches);

}  // namespace binofeat
