// Matching: the match core (first minimum of the Hamming distance), the threshold check and the
// stereo parallel check. The SystemC match executor drives MatchCore one candidate per cycle;
// match_all() is the same loop for the reference tool.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "algorithm/feature.hpp"

namespace binofeat {

enum class MatchKind { Stereo, Trace };
const char* to_string(MatchKind k);

// The candidates of a match pass laid out for offer_all(): descriptor halves and coordinates in
// arrays of their own, so that distances are computed many candidates at a time.
class CandidateTable {
  public:
    CandidateTable() = default;
    explicit CandidateTable(const std::vector<Feature>& candidates);
    std::size_t size() const { return hi_.size(); }

  private:
    friend class MatchCore;
    std::vector<std::uint64_t> hi_, lo_;
    std::vector<int> x_, y_;
    mutable std::vector<std::uint32_t> distances_;  // scratch of offer_all()
};

// One Match Core (Figure 7): A holds the query; candidates B arrive in stream order, and the
// Hamming distance register is replaced only by a strictly smaller distance, so among equal
// distances the earliest candidate wins. A second register keeps the second-smallest distance
// (the ratio test's; it costs one more distance register and comparator per core).
class MatchCore {
  public:
    void load(const Feature& query) {
        query_ = query;
        best_ = -1;
        best_distance_ = kNoDistance;
        second_distance_ = kNoDistance;
        seen_ = 0;
    }
    void offer(const Feature& candidate) {
        const int d = hamming(query_.descriptor, candidate.descriptor);
        if (d < best_distance_) {
            second_distance_ = best_distance_;
            best_distance_ = d;
            best_ = seen_;
            best_x_ = candidate.x;
            best_y_ = candidate.y;
        } else if (d < second_distance_) {
            second_distance_ = d;
        }
        ++seen_;
    }
    // offer() of every candidate of `table` in order, right after load(): the same registers,
    // computed a block of candidates at a time (the distances, then their first minimum and the
    // second-smallest distance).
    void offer_all(const CandidateTable& table);
    bool has_best() const { return best_ >= 0; }
    int best_index() const { return best_; }
    int best_distance() const { return best_distance_; }
    int second_distance() const { return second_distance_; }  // kNoDistance: one candidate
    int best_x() const { return best_x_; }
    int best_y() const { return best_y_; }
    const Feature& query() const { return query_; }

    static constexpr int kNoDistance = 1 << 30;

  private:
    Feature query_;
    int best_ = -1;
    int best_distance_ = kNoDistance;
    int second_distance_ = kNoDistance;
    int best_x_ = 0, best_y_ = 0;
    int seen_ = 0;
};

struct Match {
    int frame = 0;
    MatchKind kind = MatchKind::Stereo;
    int query = 0;  // index of the current-left record in its section
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int distance = 0;
    bool operator==(const Match& o) const {
        return frame == o.frame && kind == o.kind && query == o.query && x0 == o.x0 && y0 == o.y0 &&
               x1 == o.x1 && y1 == o.y1 && distance == o.distance;
    }
};

// The checks applied to a match core's output.
bool passes_threshold(int distance, const MatchParams& p);
bool passes_parallel(int xl, int yl, int xr, int yr, const MatchParams& p);
// The ratio test (when on): best * 100 < ratio_percent * second best; a lone candidate passes.
bool passes_ratio(int best, int second, const MatchParams& p);
// The left-right check's reverse pass: for every right point (candidate of the stereo pass),
// the index of its own best left point by the same first minimum (-1: no left point).
std::vector<int> reverse_best(const std::vector<Feature>& right, const std::vector<Feature>& left);

// The checks for a finished core; fills `out` when the result passes. `reverse`: the reverse
// pass's table, for a stereo result with the left-right check on.
bool core_result(const MatchCore& core, MatchKind kind, int frame, int query, const MatchParams& p,
                 Match& out, const std::vector<int>* reverse = nullptr);

// Every query against every candidate, in query order (with the left-right check's reverse
// pass first when it is on and the kind is stereo).
std::vector<Match> match_all(const std::vector<Feature>& queries,
                             const std::vector<Feature>& candidates, MatchKind kind, int frame,
                             const MatchParams& p);

}  // namespace binofeat
