// The result word and the UDP payload (src/io/results.*, docs/formats.md) at every coordinate
// width: the fields' places, their extremes, and the payload's two versions.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "io/results.hpp"

namespace {

using namespace binofeat;

Match match(MatchKind kind, int x0, int y0, int x1, int y1, int distance) {
    Match m;
    m.frame = 7;
    m.kind = kind;
    m.x0 = x0;
    m.y0 = y0;
    m.x1 = x1;
    m.y1 = y1;
    m.distance = distance;
    return m;
}

// The word laid out by hand: kind at 63, then the four coordinates of c bits, the distance.
std::uint64_t by_hand(const Match& m, int c) {
    const int d = 63 - 4 * c - 8;
    return (std::uint64_t{m.kind == MatchKind::Trace} << 63) |
           (static_cast<std::uint64_t>(m.x0) << (63 - c)) |
           (static_cast<std::uint64_t>(m.y0) << (63 - 2 * c)) |
           (static_cast<std::uint64_t>(m.x1) << (63 - 3 * c)) |
           (static_cast<std::uint64_t>(m.y1) << (63 - 4 * c)) |
           (static_cast<std::uint64_t>(m.distance) << d);
}

TEST(ResultWord, RoundTripsEveryFieldAtItsExtremesAtEveryWidth) {
    for (const int c : {8, 10, 11, 13}) {
        const int top = (1 << c) - 1;
        const std::vector<Match> cases = {match(MatchKind::Stereo, 0, 0, 0, 0, 0),
                                          match(MatchKind::Trace, top, top, top, top, 255),
                                          match(MatchKind::Trace, top, 0, top, 0, 0),
                                          match(MatchKind::Stereo, 0, top, 0, top, 255),
                                          match(MatchKind::Stereo, top, 0, 0, 0, 0),
                                          match(MatchKind::Stereo, 0, top, 0, 0, 0),
                                          match(MatchKind::Stereo, 0, 0, top, 0, 0),
                                          match(MatchKind::Stereo, 0, 0, 0, top, 0),
                                          match(MatchKind::Stereo, 0, 0, 0, 0, 255),
                                          match(MatchKind::Trace, 0, 0, 0, 0, 0),
                                          match(MatchKind::Trace, 1, 2, 3, 4, 5)};
        for (const Match& m : cases) {
            const std::uint64_t w = pack_result(m, c);
            EXPECT_EQ(by_hand(m, c), w) << "c=" << c;
            EXPECT_EQ(0u, w & ((std::uint64_t{1} << result_reserved_bits(c)) - 1u)) << "c=" << c;
            EXPECT_EQ(m, unpack_result(w, m.frame, c)) << "c=" << c << " word " << std::hex << w;
        }
        // A field never spills into its neighbours: all ones in one field alone.
        EXPECT_EQ(static_cast<std::uint64_t>(top) << (63 - c),
                  pack_result(match(MatchKind::Stereo, top, 0, 0, 0, 0), c));
    }
}

TEST(ResultWord, ThePapersWidthIsTheFormerLayout) {
    // bit 63 kind | 62..53 x0 | 52..43 y0 | 42..33 x1 | 32..23 y1 | 22..15 distance | 14..0 zero
    // (docs/formats.md's example word).
    const Match m = match(MatchKind::Trace, 372, 449, 374, 448, 10);
    EXPECT_EQ(0xae8e0aece0050000u, pack_result(m, kPaperCoordinateBits));
    EXPECT_EQ(15, result_reserved_bits(10));
    EXPECT_EQ(3, result_reserved_bits(kMaxCoordinateBits));  // 1 + 4 x 13 + 8 = 61 bits used
}

TEST(ResultWord, ReservedBitsAreIgnoredOnUnpacking) {
    for (const int c : {8, 10, 11, 13}) {
        const Match m = match(MatchKind::Trace, 5, 6, 7, 8, 9);
        const std::uint64_t reserved = (std::uint64_t{1} << result_reserved_bits(c)) - 1u;
        EXPECT_EQ(m, unpack_result(pack_result(m, c) | reserved, m.frame, c)) << "c=" << c;
    }
}

std::vector<std::uint64_t> words(int c) {
    const int top = (1 << c) - 1;
    return {pack_result(match(MatchKind::Stereo, top, 0, top - 1, 1, 255), c),
            pack_result(match(MatchKind::Trace, 0, top, 2, top, 0), c)};
}

TEST(Payload, VersionOneBytesForThePapersWidth) {
    const std::vector<std::uint64_t> w = {0xae8e0aece0050000u, 0x0123456789ab0000u};
    const std::vector<std::uint8_t> expected = {
        'B',  'F',  1,    1,    0x01, 0x02, 0x00, 0x03, 0x00, 0x02, 0xae, 0x8e, 0x0a,
        0xec, 0xe0, 0x05, 0x00, 0x00, 0x01, 0x23, 0x45, 0x67, 0x89, 0xab, 0x00, 0x00};
    EXPECT_EQ(expected, make_payload(0x102, 3, true, w.data(), w.size(), kPaperCoordinateBits));
    EXPECT_EQ(0, make_payload(0, 0, false, w.data(), 1, kPaperCoordinateBits)[3]);
    PayloadView v;
    ASSERT_TRUE(parse_payload(expected.data(), expected.size(), v));
    EXPECT_EQ(kPaperCoordinateBits, v.coordinate_bits);
    EXPECT_EQ(0x102, v.frame);
    EXPECT_EQ(3, v.sequence);
    EXPECT_TRUE(v.last);
    EXPECT_EQ(w, v.words);
}

TEST(Payload, VersionTwoCarriesTheWidthInTheFlags) {
    for (const int c : {8, 9, 11, 12, 13}) {
        for (const bool last : {false, true}) {
            const std::vector<std::uint64_t> w = words(c);
            const std::vector<std::uint8_t> p = make_payload(9, 1, last, w.data(), w.size(), c);
            ASSERT_EQ(kPayloadHeader + 8 * w.size(), p.size());
            EXPECT_EQ(2, p[2]) << "c=" << c;
            EXPECT_EQ((c << 4) | (last ? 1 : 0), p[3]) << "c=" << c;
            PayloadView v;
            ASSERT_TRUE(parse_payload(p.data(), p.size(), v)) << "c=" << c;
            EXPECT_EQ(c, v.coordinate_bits);
            EXPECT_EQ(last, v.last);
            EXPECT_EQ(9, v.frame);
            EXPECT_EQ(1, v.sequence);
            EXPECT_EQ(w, v.words);
            EXPECT_EQ(match(MatchKind::Trace, 0, (1 << c) - 1, 2, (1 << c) - 1, 0),
                      unpack_result(v.words[1], 7, v.coordinate_bits));
        }
    }
}

TEST(Payload, RefusesWhatMakePayloadDoesNotWrite) {
    const std::vector<std::uint64_t> w = words(11);
    const std::vector<std::uint8_t> good = make_payload(1, 0, true, w.data(), w.size(), 11);
    PayloadView v;
    ASSERT_TRUE(parse_payload(good.data(), good.size(), v));
    // Version 2 with the paper's width (that is version 1), or a width out of range.
    for (const int c : {0, 7, 10, 14, 15}) {
        std::vector<std::uint8_t> p = good;
        p[3] = static_cast<std::uint8_t>((c << 4) | 1);
        EXPECT_FALSE(parse_payload(p.data(), p.size(), v)) << "c=" << c;
    }
    for (const std::uint8_t version : {0, 3, 255}) {
        std::vector<std::uint8_t> p = good;
        p[2] = version;
        EXPECT_FALSE(parse_payload(p.data(), p.size(), v)) << int{version};
    }
    // Version 1 reads its flags' upper nibble as undefined bits, not as a width.
    std::vector<std::uint8_t> p = make_payload(1, 0, true, w.data(), w.size(), 10);
    p[3] = 0xB1;
    ASSERT_TRUE(parse_payload(p.data(), p.size(), v));
    EXPECT_EQ(kPaperCoordinateBits, v.coordinate_bits);
    EXPECT_TRUE(v.last);
}

}  // namespace
