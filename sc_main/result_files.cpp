#include "result_files.hpp"

#include <algorithm>
#include <cerrno>

namespace binofeat {

ResultFiles::ResultFiles(const std::string& dir, const std::string& shown_dir)
    : dir_(dir), shown_dir_(shown_dir) {
    features_.open(dir + "/features.csv", std::ios::binary | std::ios::trunc);
    matches_file_.open(dir + "/matches.csv", std::ios::binary | std::ios::trunc);
    pcap_.open(dir + "/ethernet.pcap", std::ios::binary | std::ios::trunc);
    features_ << kFeaturesCsvHeader;
    matches_file_ << kMatchesCsvHeader;
    pcap_ << pcap_header();
    check(features_, "features.csv");
    check(matches_file_, "matches.csv");
    check(pcap_, "ethernet.pcap");
}

void ResultFiles::check(std::ofstream& out, const std::string& name) const {
    if (!out) throw InputError(write_error(shown_dir_ + "/" + name, errno ? errno : EIO));
}

void ResultFiles::image_features(ImageFeatures&& f) {
    open_[f.frame].images.push_back(std::move(f));
}

void ResultFiles::packet(PcapRecord&& r) {
    buf_.clear();
    append_pcap_record(buf_, r);
    pcap_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    check(pcap_, "ethernet.pcap");
    // What the PC receives: the matches of the packets it can decode.
    PayloadView v;
    if (!udp_payload(r.frame, payload_) || !parse_payload(payload_.data(), payload_.size(), v))
        return;
    Frame& f = open_[v.frame];
    for (std::uint64_t w : v.words)
        f.matches.push_back(unpack_result(w, v.frame, v.coordinate_bits));
    if (v.last) {
        f.complete = true;
        write_ready();
    }
}

void ResultFiles::write_ready() {
    while (!open_.empty() && open_.begin()->first <= next_ && open_.begin()->second.complete) {
        auto it = open_.begin();
        write_frame(it->first, it->second);
        next_ = it->first + 1;
        open_.erase(it);
    }
}

void ResultFiles::write_frame(int frame, Frame& f) {
    // The reference's order: left image before right, stereo matches before trace matches,
    // then by the first point's row and column.
    std::stable_sort(
        f.images.begin(), f.images.end(),
        [](const ImageFeatures& a, const ImageFeatures& b) { return a.camera < b.camera; });
    std::stable_sort(f.matches.begin(), f.matches.end(), [](const Match& a, const Match& b) {
        if (a.kind != b.kind) return a.kind == MatchKind::Stereo;
        if (a.y0 != b.y0) return a.y0 < b.y0;
        return a.x0 < b.x0;
    });
    buf_.clear();
    for (const ImageFeatures& img : f.images) append_features_csv(buf_, img);
    features_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
    append_matches_csv(buf_, f.matches);
    matches_file_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    check(features_, "features.csv");
    check(matches_file_, "matches.csv");
    matches_ += f.matches.size();
    if (on_frame) on_frame(frame, f.images, f.matches);
}

void ResultFiles::finish() {
    for (auto& [frame, f] : open_) write_frame(frame, f);
    open_.clear();
    for (std::ofstream* out : {&features_, &matches_file_, &pcap_}) out->close();
    check(features_, "features.csv");
    check(matches_file_, "matches.csv");
    check(pcap_, "ethernet.pcap");
}

}  // namespace binofeat
