// The results of a run written as they appear (docs/formats.md): features.csv, matches.csv and
// ethernet.pcap grow frame by frame, so a run holds only the frames still in flight. A frame's
// rows are written once its last packet has left (its matches are all known) and every
// earlier frame's have been; what is still open at the end is written then. The files come
// out byte for byte as if every result had been kept and sorted at the end.
#pragma once

#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "io/io.hpp"
#include "io/results.hpp"
#include "soc.hpp"

namespace binofeat {

class ResultFiles : public model::ResultSink {
  public:
    // The files go into folder `dir` (which exists).
    // Writes into `dir`; messages name the files as in `shown_dir` (the output folder the
    // staging folder `dir` stands for).
    ResultFiles(const std::string& dir, const std::string& shown_dir);
    void image_features(ImageFeatures&& f) override;
    void packet(PcapRecord&& r) override;
    // Writes the frames still open and closes the files.
    void finish();
    std::size_t matches() const { return matches_; }
    // Called for each frame as it is written, in frame order (--accuracy).
    std::function<void(int frame, const std::vector<ImageFeatures>&, const std::vector<Match>&)>
        on_frame;

  private:
    struct Frame {
        std::vector<ImageFeatures> images;
        std::vector<Match> matches;
        bool complete = false;
    };
    void write_ready();
    void write_frame(int frame, Frame& f);
    void check(std::ofstream& out, const std::string& name) const;

    std::string dir_, shown_dir_;
    std::ofstream features_, matches_file_, pcap_;
    std::map<int, Frame> open_;
    int next_ = 0;  // the next frame to write
    std::size_t matches_ = 0;
    std::string buf_;
    std::vector<std::uint8_t> payload_;
};

}  // namespace binofeat
