// BRIEF sampling pattern. Calonder et al.'s isotropic Gaussian (G II in their paper): each point
// of a pair is drawn independently from N(0, sigma^2) with sigma = N / 5 = 9.8 for N = 49.
// Generator, so that anyone can re-derive docs/brief_pattern.csv:
//   - std::mt19937 seeded with kBriefSeed (its output sequence is fixed by the C++ standard);
//   - u = (draw + 0.5) / 2^32 for a uniform in (0, 1);
//   - Box-Muller with two uniforms: z = sqrt(-2 ln u1) * cos(2 pi u2), one normal per two draws;
//   - offset = round(sigma * z), clipped to [-24, 24]; drawn in the order x1, y1, x2, y2;
//   - a pair whose two points coincide is drawn again (its bit would always be 0).
#include <algorithm>
#include <cmath>
#include <random>

#include "algorithm/feature.hpp"

namespace binofeat {

BriefPattern generate_brief_pattern(std::uint32_t seed) {
    std::mt19937 rng(seed);
    const double sigma = kBriefWindow / 5.0;
    const double two_pi = 6.283185307179586476925;
    auto uniform = [&] { return (static_cast<double>(rng()) + 0.5) / 4294967296.0; };
    auto offset = [&] {
        const double u1 = uniform();
        const double u2 = uniform();
        const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(two_pi * u2);
        const long v = std::lround(sigma * z);
        return static_cast<int>(std::clamp<long>(v, -kBriefRadius, kBriefRadius));
    };
    BriefPattern pattern{};
    for (auto& p : pattern) {
        do {
            p.x1 = offset();
            p.y1 = offset();
            p.x2 = offset();
            p.y2 = offset();
        } while (p.x1 == p.x2 && p.y1 == p.y2);
    }
    return pattern;
}

const BriefPattern& default_brief_pattern() {
    static const BriefPattern pattern = generate_brief_pattern(kBriefSeed);
    return pattern;
}

std::string Descriptor::hex() const {
    static const char digits[] = "0123456789abcdef";
    std::string s(32, '0');
    for (int i = 0; i < 16; ++i) {
        s[15 - i] = digits[(hi >> (4 * i)) & 0xF];
        s[31 - i] = digits[(lo >> (4 * i)) & 0xF];
    }
    return s;
}

}  // namespace binofeat
