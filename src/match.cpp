#include "match.hpp"

#include <cstdlib>

namespace binofeat {

const char* to_string(MatchKind k) {
    return k == MatchKind::Stereo ? "stereo" : "trace";
}

bool passes_threshold(int distance, const MatchParams& p) {
    return distance <= p.hamming_threshold;
}

bool passes_parallel(int xl, int yl, int xr, int yr, const MatchParams& p) {
    const int disparity = xl - xr;
    return std::abs(yl - yr) <= p.parallel_tolerance && disparity >= 0 &&
           disparity <= p.max_disparity;
}

bool core_result(const MatchCore& core, MatchKind kind, int frame, int query, const MatchParams& p,
                 Match& out) {
    if (!core.has_best() || !passes_threshold(core.best_distance(), p)) return false;
    const Feature& q = core.query();
    if (kind == MatchKind::Stereo && !passes_parallel(q.x, q.y, core.best_x(), core.best_y(), p)) {
        return false;
    }
    out = Match{frame, kind, query, q.x, q.y, core.best_x(), core.best_y(), core.best_distance()};
    return true;
}

std::vector<Match> match_all(const std::vector<Feature>& queries,
                             const std::vector<Feature>& candidates, MatchKind kind, int frame,
                             const MatchParams& p) {
    std::vector<Match> out;
    MatchCore core;
    for (std::size_t i = 0; i < queries.size(); ++i) {
        core.load(queries[i]);
        for (const Feature& c : candidates) core.offer(c);
        Match m;
        if (core_result(core, kind, frame, static_cast<int>(i), p, m)) out.push_back(m);
    }
    return out;
}

}  // namespace binofeat
