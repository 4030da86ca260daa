// The RTL match executor and multi buffer (rtl/) against the golden C++, verilated: real key-point
// records (the golden extractor on the built-in scene and on opencv-doc images at 160x120) are
// written into the RTL multi buffer, frames run through the RTL matcher, and
//   (a) every result word equals, bit for bit, the golden match_all() of src/algorithm/match.hpp
//       for the trace and the stereo pass, in the order the cores send them;
//   (b) every frame's cycles equal the documented contract (docs/timing.md, the Match executor
//       row), state by state: per iteration LOAD g, RUNNING max(|RR|, |RP|) + CORE_LATENCY,
//       TRANSPORT one cycle per enabled core plus the cycles a word waited for tx_ready, CLEAR
//       CLEAR_CYCLES; with the left-right check the reverse pass first.
// The expectations come from the golden functions and the contract, never from the RTL.
// With BINOFEAT_INJECT_EXTRA_STAGE the RTL has one more distance register (a fault): the values
// still agree, and the cycle check must fail by exactly one cycle per iteration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>

#include "algorithm/extractor.hpp"
#include "algorithm/match.hpp"
#include "io/image_io.hpp"
#include "io/results.hpp"
#include "rtl_match_bench.hpp"
#include "scene/scene.hpp"

#ifdef BINOFEAT_INJECT_EXTRA_STAGE
#include "Vmatch_three_injected.h"
using Three = Vmatch_three_injected;
#else
#include "Vmatch_four.h"
#include "Vmatch_one.h"
#include "Vmatch_paper.h"
#include "Vmatch_three.h"
using Three = Vmatch_three;
#endif

namespace binofeat::rtl_test {
namespace {

constexpr int kWidth = 160, kHeight = 120;
// The verilated models' parameters (cmake/rtl.cmake, the verilate() calls).
struct Design {
    int cores, core_latency, clear_cycles, section_records;
};
// kPaper is the design point scripts/synth.sh synthesizes (configs/paper.cfg), without the
// ratio-test and left-right hardware.
constexpr Design kOne{1, 2, 1, 256}, kThree{3, 2, 1, 256}, kFour{4, 3, 0, 64},
    kPaper{8, 2, 1, 1024};

struct StereoFrame {
    std::vector<Feature> left, right;
};

std::vector<StereoFrame> scene_frames(int n, double threshold = ExtractorParams{}.threshold) {
    ExtractorParams params;
    params.threshold = threshold;
    SceneParams p;
    p.width = kWidth;
    p.height = kHeight;
    p.frames = n;
    const SceneGenerator scene(p);
    std::vector<StereoFrame> out;
    for (int k = 0; k < n; ++k) {
        const SceneFrame f = scene.render(k, false);
        out.push_back({extract(f.left, params), extract(f.right, params)});
    }
    return out;
}

#ifndef BINOFEAT_INJECT_EXTRA_STAGE
// A 640x480 opencv-doc image averaged over 4x4 blocks to 160x120.
ImageU8 shrink(const ImageU8& img) {
    ImageU8 out(kWidth, kHeight);
    const int fx = img.width / kWidth, fy = img.height / kHeight;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            int sum = 0;
            for (int j = 0; j < fy; ++j)
                for (int i = 0; i < fx; ++i) sum += img.at(x * fx + i, y * fy + j);
            out.at(x, y) = static_cast<std::uint8_t>((sum + fx * fy / 2) / (fx * fy));
        }
    return out;
}

std::vector<StereoFrame> opencv_frames() {
    std::vector<StereoFrame> out;
    for (const char* n : {"01", "02", "03", "04", "05"}) {
        const std::string dir = BINOFEAT_DATA;
        out.push_back({extract(shrink(load_grey(dir + "/left" + n + ".jpg")), ExtractorParams{}),
                       extract(shrink(load_grey(dir + "/right" + n + ".jpg")), ExtractorParams{})});
    }
    return out;
}
#endif

// What the golden chain expects of frame k: the result words in the order TRANSPORT sends them
// (query by query, trace before stereo), and the runs of FSM states of the contract.
struct Expected {
    std::vector<std::uint64_t> words;
    std::vector<Run> runs;  // stalls left 0: the check adds those measured
    std::uint64_t cycles = 0;
    int iterations = 0;
    std::uint64_t stalls = 0;  // cycles a word waited for tx_ready
};

Expected expect(const std::vector<Feature>& rl, const std::vector<Feature>& rr,
                const std::vector<Feature>& rp, bool trace, bool stereo, const MatchParams& p,
                const Design& d, int k) {
    Expected e;
    const std::vector<Match> t =
        trace ? match_all(rl, rp, MatchKind::Trace, k, p) : std::vector<Match>{};
    const std::vector<Match> s =
        stereo ? match_all(rl, rr, MatchKind::Stereo, k, p) : std::vector<Match>{};
    std::size_t it = 0, is = 0;
    for (int q = 0; q < static_cast<int>(rl.size()); ++q) {
        if (it < t.size() && t[it].query == q)
            e.words.push_back(pack_result(t[it++], kPaperCoordinateBits));
        if (is < s.size() && s[is].query == q)
            e.words.push_back(pack_result(s[is++], kPaperCoordinateBits));
    }
    auto iterations = [&](std::size_t queries, std::size_t candidates, int kinds) {
        for (std::size_t q0 = 0; q0 < queries; q0 += static_cast<std::size_t>(d.cores)) {
            const auto g = std::min<std::size_t>(static_cast<std::size_t>(d.cores), queries - q0);
            e.runs.push_back({Fsm::Load, g, 0});
            e.runs.push_back(
                {Fsm::Running, candidates + static_cast<std::size_t>(d.core_latency), 0});
            e.runs.push_back({Fsm::Transport, g * static_cast<std::size_t>(kinds), 0});
            if (d.clear_cycles > 0)
                e.runs.push_back({Fsm::Clear, static_cast<std::uint64_t>(d.clear_cycles), 0});
            ++e.iterations;
        }
    };
    if (stereo && p.left_right && !rr.empty()) iterations(rr.size(), rl.size(), 1);
    const std::size_t candidates = std::max(stereo ? rr.size() : 0, trace ? rp.size() : 0);
    iterations(trace || stereo ? rl.size() : 0, candidates, (trace ? 1 : 0) + (stereo ? 1 : 0));
    for (const Run& r : e.runs) e.cycles += r.cycles;
    return e;
}

std::string describe(std::uint64_t word) {
    const Match m = unpack_result(word, 0, kPaperCoordinateBits);
    std::ostringstream o;
    o << to_string(m.kind) << " (" << m.x0 << "," << m.y0 << ")->(" << m.x1 << "," << m.y1
      << ") d=" << m.distance;
    return o.str();
}

struct Outcome {
    int frames = 0, words = 0, value_failures = 0, cycle_failures = 0;
    long long cycle_excess = 0;  // measured - contract, summed over frames
    int iterations = 0;
    std::uint64_t stalls = 0;  // cycles a word waited for tx_ready
};

// Writes the frames' images into the RTL multi buffer, runs the RTL matcher and compares every
// frame with the golden chain. Value mismatches are test failures; cycle mismatches are failures
// unless `cycles_may_differ` (the injected build counts them instead).
template <typename Top>
Outcome check(const std::vector<StereoFrame>& frames, const BenchSettings& settings,
              const Design& d, bool cycles_may_differ = false) {
    std::vector<Image> images;
    std::vector<StereoFrame> stored;  // the records the sections keep
    for (int k = 0; k < static_cast<int>(frames.size()); ++k) {
        images.push_back({k, 0, frames[k].left});
        if (settings.binocular) images.push_back({k, 1, frames[k].right});
        StereoFrame s = frames[k];
        apply_record_cap(s.left, d.section_records);
        apply_record_cap(s.right, d.section_records);
        stored.push_back(std::move(s));
    }
    Bench<Top> bench(settings);
    EXPECT_TRUE(bench.run(images, frames.size())) << "the RTL did not finish every frame";
    Outcome out;
    for (std::size_t k = 0; k < bench.frames().size() && k < frames.size(); ++k) {
        const FrameRecord& f = bench.frames()[k];
        const std::vector<Feature>& rl = stored[k].left;
        const std::vector<Feature> rr =
            settings.binocular ? stored[k].right : std::vector<Feature>{};
        const std::vector<Feature> rp = k > 0 ? stored[k - 1].left : std::vector<Feature>{};
        const Expected e =
            expect(rl, rr, rp, k > 0, settings.binocular, settings.params, d, static_cast<int>(k));
        ++out.frames;
        out.words += static_cast<int>(f.words.size());
        out.iterations += e.iterations;
        out.stalls += f.stalls;
        EXPECT_EQ(f.words.size(), e.words.size()) << "frame " << k;
        bool values_ok = f.words.size() == e.words.size();
        for (std::size_t i = 0; i < std::min(f.words.size(), e.words.size()); ++i) {
            if (f.words[i] == e.words[i]) continue;
            values_ok = false;
            ADD_FAILURE() << "frame " << k << " word " << i << ": RTL " << describe(f.words[i])
                          << ", golden " << describe(e.words[i]);
            break;
        }
        out.value_failures += values_ok ? 0 : 1;

        // Cycles: state by state, then the frame (the stalls are what the Tx port measured).
        std::vector<Run> measured = f.runs, contract = e.runs;
        for (Run& r : measured) {
            if (r.state != Fsm::Transport) continue;  // a stall anywhere else is a difference
            r.cycles -= r.stalls;
            r.stalls = 0;
        }
        const long long excess =
            static_cast<long long>(f.end - f.start) - static_cast<long long>(e.cycles + f.stalls);
        out.cycle_excess += excess;
        const bool cycles_ok = measured == contract && excess == 0;
        out.cycle_failures += cycles_ok ? 0 : 1;
        if (!cycles_may_differ) {
            EXPECT_EQ(excess, 0) << "frame " << k << ": " << (f.end - f.start)
                                 << " cycles, contract " << e.cycles << " + " << f.stalls
                                 << " stalled";
            EXPECT_TRUE(measured == contract) << "frame " << k << ": the states' runs differ";
        }
    }
    std::printf(
        "  %d frames, %d result words, %d iterations, %llu stalled cycles, cycle excess %lld\n",
        out.frames, out.words, out.iterations, static_cast<unsigned long long>(out.stalls),
        out.cycle_excess);
    return out;
}

struct Variant {
    bool ratio, left_right;
};
constexpr Variant kPlain{false, false}, kRatio{true, false}, kLeftRight{false, true},
    kBoth{true, true};

// The default thresholds (MatchParams), with the ratio test at 80 % and the left-right check.
MatchParams variant(const Variant& v) {
    MatchParams p;
    if (v.ratio) p.ratio_percent = 80;
    p.left_right = v.left_right;
    return p;
}

const std::vector<StereoFrame>& scene() {
    static const std::vector<StereoFrame> f = scene_frames(4);
    return f;
}

// The scene with a low detector threshold: more records than a section holds (the multi buffer
// of the four-core model keeps its first 64).
const std::vector<StereoFrame>& dense_scene() {
    static const std::vector<StereoFrame> f = scene_frames(3, 2.0);
    return f;
}

TEST(RtlMatchExecutor, TheRecordsAreReal) {
    for (const StereoFrame& f : scene()) {
        EXPECT_GT(f.left.size(), 8u);
        EXPECT_GT(f.right.size(), 8u);
    }
    std::printf("  scene: %zu / %zu records in frame 0 (left / right); dense: %zu / %zu\n",
                scene()[0].left.size(), scene()[0].right.size(), dense_scene()[0].left.size(),
                dense_scene()[0].right.size());
}

#ifndef BINOFEAT_INJECT_EXTRA_STAGE
TEST(RtlMatchExecutor, OneCoreDefaultThresholdsOnTheScene) {
    check<Vmatch_one>(scene(), BenchSettings{}, kOne);
}

TEST(RtlMatchExecutor, OneCoreRatioAndLeftRightVariants) {
    for (const Variant& v : {kRatio, kLeftRight, kBoth}) {
        BenchSettings s;
        s.params = variant(v);
        check<Vmatch_one>(scene(), s, kOne);
    }
}

TEST(RtlMatchExecutor, ThreeCoresDefaultAndVariantsOnTheScene) {
    for (const Variant& v : {kPlain, kRatio, kLeftRight, kBoth}) {
        BenchSettings s;
        s.params = variant(v);
        check<Vmatch_three>(scene(), s, kThree);
    }
}

TEST(RtlMatchExecutor, ThreeCoresOnOpencvImages) {
    const std::vector<StereoFrame> frames = opencv_frames();
    check<Vmatch_three>(frames, BenchSettings{}, kThree);
    BenchSettings s;
    s.params = variant(kBoth);
    check<Vmatch_three>(frames, s, kThree);
}

TEST(RtlMatchExecutor, FullSectionsKeepTheirFirstRecords) {
    EXPECT_GT(dense_scene()[0].left.size(), static_cast<std::size_t>(kFour.section_records));
    check<Vmatch_four>(dense_scene(), BenchSettings{}, kFour);
    check<Vmatch_three>(dense_scene(), BenchSettings{}, kThree);
    BenchSettings s;
    s.params = variant(kBoth);
    check<Vmatch_four>(dense_scene(), s, kFour);
}

TEST(RtlMatchExecutor, BackPressureStallsTransportOnly) {
    BenchSettings s;
    s.tx_depth = 2;
    s.drain_period = 5;
    const Outcome o = check<Vmatch_three>(scene(), s, kThree);
    EXPECT_GT(o.stalls, 0u);
    s.params = variant(kLeftRight);
    check<Vmatch_four>(scene(), s, kFour);
    s.tx_depth = 1;
    s.drain_period = 3;
    EXPECT_GT(check<Vmatch_one>(scene(), s, kOne).stalls, 0u);
    EXPECT_GT(check<Vmatch_three>(dense_scene(), s, kThree).stalls, 0u);
}

TEST(RtlMatchExecutor, DeeperPipelineAndNoClearCycles) {
    check<Vmatch_four>(scene(), BenchSettings{}, kFour);
    check<Vmatch_four>(opencv_frames(), BenchSettings{}, kFour);
}

TEST(RtlMatchExecutor, MonocularTracesOnlyAndFrameZeroHasNoWork) {
    BenchSettings s;
    s.binocular = false;
    check<Vmatch_three>(scene(), s, kThree);
}

TEST(RtlMatchExecutor, EightCoresAtTheSynthesizedDesignPoint) {
    check<Vmatch_paper>(scene(), BenchSettings{}, kPaper);
    check<Vmatch_paper>(opencv_frames(), BenchSettings{}, kPaper);
    BenchSettings s;
    s.tx_depth = 2;
    s.drain_period = 4;
    EXPECT_GT(check<Vmatch_paper>(dense_scene(), s, kPaper).stalls, 0u);
}

TEST(RtlMatchExecutor, FramesThatWaitForTheirImages) {
    BenchSettings s;
    s.write_gap = 40;  // the writer is slower than the matcher: it waits for each frame
    check<Vmatch_four>(scene(), s, kFour);
}
#else
// The injected register stage: the same words, and one cycle more per iteration (RUNNING DONE
// follows the pipeline), which the cycle check reports.
TEST(RtlMatchExecutorInjected, TheCycleCheckCatchesOneExtraStage) {
    for (const Variant& v : {kPlain, kBoth}) {
        BenchSettings s;
        s.params = variant(v);
        const Outcome o = check<Three>(scene(), s, kThree, true);
        EXPECT_EQ(o.value_failures, 0);
        EXPECT_EQ(o.cycle_failures, o.frames);
        EXPECT_EQ(o.cycle_excess, o.iterations);
    }
}

// The same check as the regular build's, expected to fail (CTest WILL_FAIL).
TEST(RtlMatchExecutorInjected, ContractCheck) {
    check<Three>(scene(), BenchSettings{}, kThree);
}
#endif

}  // namespace
}  // namespace binofeat::rtl_test
