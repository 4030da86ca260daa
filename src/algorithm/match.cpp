#include "algorithm/match.hpp"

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

bool passes_ratio(int best, int second, const MatchParams& p) {
    if (p.ratio_percent <= 0 || second == MatchCore::kNoDistance) return true;
    return best * 100 < p.ratio_percent * second;
}

std::vector<int> reverse_best(const std::vector<Feature>& right, const std::vector<Feature>& left) {
    std::vector<int> out(right.size(), -1);
    MatchCore core;
    for (std::size_t j = 0; j < right.size(); ++j) {
        core.load(right[j]);
        for (const Feature& c : left) core.offer(c);
        out[j] = core.best_index();
    }
    return out;
}

bool core_result(const MatchCore& core, MatchKind kind, int frame, int query, const MatchParams& p,
                 Match& out, const std::vector<int>* reverse) {
    if (!core.has_best() || !passes_threshold(core.best_distance(), p)) return false;
    if (kind == MatchKind::Stereo && p.left_right && reverse != nullptr &&
        (*reverse)[static_cast<std::size_t>(core.best_index())] != query)
        return false;
    if (!passes_ratio(core.best_distance(), core.second_distance(), p)) return false;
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
    const bool lr = kind == MatchKind::Stereo && p.left_right;
    const std::vector<int> reverse = lr ? reverse_best(candidates, queries) : std::vector<int>{};
    MatchCore core;
    for (std::size_t i = 0; i < queries.size(); ++i) {
        core.load(queries[i]);
        for (const Feature& c : candidates) core.offer(c);
        Match m;
        if (core_result(core, kind, frame, static_cast<int>(i), p, m, lr ? &reverse : nullptr))
            out.push_back(m);
    }
    return out;
}

}  // namespace binofeat
