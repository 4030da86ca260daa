#include "algorithm/match.hpp"

#include <hwy/highway.h>

#include <cstdlib>

namespace binofeat {

namespace hn = hwy::HWY_NAMESPACE;

const char* to_string(MatchKind k) {
    return k == MatchKind::Stereo ? "stereo" : "trace";
}

CandidateTable::CandidateTable(const std::vector<Feature>& candidates) {
    const std::size_t n = candidates.size();
    hi_.resize(n);
    lo_.resize(n);
    x_.resize(n);
    y_.resize(n);
    distances_.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
        hi_[j] = candidates[j].descriptor.hi;
        lo_[j] = candidates[j].descriptor.lo;
        x_[j] = candidates[j].x;
        y_[j] = candidates[j].y;
    }
}

void MatchCore::offer_all(const CandidateTable& t) {
    const std::size_t n = t.size();
    if (n == 0) return;
    const std::uint64_t qh = query_.descriptor.hi, ql = query_.descriptor.lo;
    const std::uint64_t* __restrict hi = t.hi_.data();
    const std::uint64_t* __restrict lo = t.lo_.data();
    std::uint32_t* __restrict d = t.distances_.data();
    // Two passes the compiler vectorises (vector popcount where the target has one): the
    // distances and their minimum; then the first index of the minimum, how often it occurs and
    // the least distance above it. The second-smallest distance of the multiset is the minimum
    // again when it occurs twice.
    std::uint32_t least = kNoDistance;
    for (std::size_t j = 0; j < n; ++j) {
        const std::uint32_t v = static_cast<std::uint32_t>(__builtin_popcountll(hi[j] ^ qh) +
                                                           __builtin_popcountll(lo[j] ^ ql));
        d[j] = v;
        least = v < least ? v : least;
    }
    const hn::ScalableTag<std::uint32_t> du;
    const std::size_t lanes = hn::Lanes(du);
    const auto vleast = hn::Set(du, least);
    const auto vnone = hn::Set(du, std::uint32_t{kNoDistance});
    auto vabove = vnone;
    std::size_t first = n, count = 0, j = 0;
    for (; j + lanes <= n; j += lanes) {
        const auto v = hn::LoadU(du, d + j);
        const auto is_least = hn::Eq(v, vleast);
        vabove = hn::Min(vabove, hn::IfThenElse(is_least, vnone, v));
        const std::size_t k = hn::CountTrue(du, is_least);
        if (k != 0 && first == n) {
            first = j + static_cast<std::size_t>(hn::FindFirstTrue(du, is_least));
        }
        count += k;
    }
    std::uint32_t above = hn::GetLane(hn::MinOfLanes(du, vabove));
    for (; j < n; ++j) {
        if (d[j] == least) {
            if (first == n) first = j;
            ++count;
        } else if (d[j] < above) {
            above = d[j];
        }
    }
    const std::uint32_t second = count >= 2 ? least : above;
    best_ = static_cast<int>(first);
    best_distance_ = static_cast<int>(least);
    second_distance_ = static_cast<int>(second);
    best_x_ = t.x_[first];
    best_y_ = t.y_[first];
    seen_ = static_cast<int>(n);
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
    const CandidateTable table(left);
    MatchCore core;
    for (std::size_t j = 0; j < right.size(); ++j) {
        core.load(right[j]);
        core.offer_all(table);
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
    const CandidateTable table(candidates);
    MatchCore core;
    for (std::size_t i = 0; i < queries.size(); ++i) {
        core.load(queries[i]);
        core.offer_all(table);
        Match m;
        if (core_result(core, kind, frame, static_cast<int>(i), p, m, lr ? &reverse : nullptr))
            out.push_back(m);
    }
    return out;
}

}  // namespace binofeat
