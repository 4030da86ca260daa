// The RTL feature extractor (rtl/feature_extractor/) against the golden C++, verilated at
// 160x120 and driven one clock at a time: images stream in as AXI-Stream beats (one pixel per
// beat, tuser on an image's first pixel, tlast on a row's last), and
//   (a) values: every emitted record (x, y, descriptor), bit for bit and in order, equals
//       binofeat::extract() of the same image with the same ExtractorParams (fixed-point
//       datapath), and no other record is emitted;
//   (b) cycles: every record is emitted exactly kPipelineCycles after the beat of the pixel
//       that completes its windows, pixel (x + 28, y + 28) of its image (docs/timing.md, the
//       Feature extractor row: initiation interval 1, no per-line overhead, a key point leaves a
//       fixed pipeline depth after that pixel enters), with or without idle cycles between
//       beats, rows and images, and when an image is cut short by the next one's tuser.
// The expectations come from extract() and the contract, never from the RTL. A second model has
// a 21-bit integral word, which wraps at 160x120 (255 x 160 x 120 > 2^21), against extract() with
// integral_bits = 21; a third is verilated at 200x90 (neither side a power of two). With
// BINOFEAT_INJECT_EXTRA_STAGE (test_rtl_feature_extractor_injected) the RTL has one more output
// register (a fault): the values still agree, and the cycle check must report every key point
// exactly one cycle late.
#include <gtest/gtest.h>
#include <verilated.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#ifdef BINOFEAT_INJECT_EXTRA_STAGE
#include "Vfeature_extractor_160x120_injected.h"
using Model = Vfeature_extractor_160x120_injected;
#else
#include "Vfeature_extractor_160x120.h"
#include "Vfeature_extractor_160x120_integral21.h"
#include "Vfeature_extractor_200x90.h"
using Model = Vfeature_extractor_160x120;
#endif
#include "algorithm/extractor.hpp"
#include "algorithm/kernels.hpp"
#include "io/image_io.hpp"
#include "scene/scene.hpp"

namespace binofeat::rtl_test {
namespace {

constexpr int kWidth = 160, kHeight = 120;  // the main models' WIDTH, HEIGHT
constexpr int kReach = kDescribeReach;      // 28: the pixel that completes a key point's windows
// The contract's pipeline depth: the record is valid in the 9th cycle after the completing
// beat's (rtl/feature_extractor/feature_extractor.sv, stages c0..c9).
constexpr std::uint64_t kPipelineCycles = 9;

// Idle cycles in the stream: before a beat (0..beat_gap_max, pseudo-random), after each row
// and after each image.
struct Gaps {
    int beat_gap_max = 0;
    int row_gap = 0;
    int image_gap = 0;
    std::uint32_t seed = 1;
};

struct Emitted {
    std::uint64_t cycle;
    int x, y;
    Descriptor descriptor;
};

struct StreamRun {
    std::vector<Emitted> records;
    std::vector<std::vector<std::uint64_t>> beat_cycle;  // per image, per pixel y * W + x
    std::uint64_t cycles = 0;
};

// Streams the images; image i stops after rows[i] rows when `rows` gives it (an image cut short:
// the next one's s_tuser comes early).
template <typename Top>
StreamRun stream(const std::vector<ImageU8>& images, const ExtractorParams& params,
                 const Gaps& gaps, const std::vector<int>& rows = {}) {
    auto context = std::make_unique<VerilatedContext>();
    auto top = std::make_unique<Top>(context.get(), "top");
    StreamRun run;
    std::uint64_t cycle = 0;
    std::uint32_t random = gaps.seed;
    // One cycle: the clock falls with this cycle's inputs, the outputs of this cycle's registers
    // are sampled, the clock rises.
    const auto step = [&] {
        top->clock = 0;
        top->eval();
        if (top->s_tready == 0) ADD_FAILURE() << "s_tready low in cycle " << cycle;
        if (top->record_valid) {
            const auto bit = [&](int b) { return (top->record[b / 32] >> (b % 32)) & 1u; };
            Emitted e{cycle, 0, 0, {}};
            for (int b = 0; b < 10; ++b) {
                e.y |= static_cast<int>(bit(b)) << b;
                e.x |= static_cast<int>(bit(10 + b)) << b;
            }
            for (int i = 0; i < kBriefPairs; ++i) {
                if (bit(147 - i)) e.descriptor.set_bit(i);
            }
            run.records.push_back(e);
        }
        top->clock = 1;
        top->eval();
        ++cycle;
    };
    const auto idle = [&](int n) {
        top->s_tvalid = 0;
        top->s_tuser = 0;
        top->s_tlast = 0;
        top->s_tdata = 0;
        for (int i = 0; i < n; ++i) step();
    };
    top->threshold = fixed_constants(params).threshold_q;
    top->reset = 1;
    idle(3);
    top->reset = 0;
    for (std::size_t i = 0; i < images.size(); ++i) {
        const ImageU8& img = images[i];
        const int height = i < rows.size() ? rows[i] : img.height;
        std::vector<std::uint64_t> beats(static_cast<std::size_t>(img.width) * img.height);
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < img.width; ++x) {
                if (gaps.beat_gap_max > 0) {
                    random = random * 1664525u + 1013904223u;
                    idle(static_cast<int>((random >> 16) % (gaps.beat_gap_max + 1u)));
                }
                top->s_tvalid = 1;
                top->s_tdata = img.at(x, y);
                top->s_tuser = x == 0 && y == 0;
                top->s_tlast = x == img.width - 1;
                beats[static_cast<std::size_t>(y) * img.width + x] = cycle;
                step();
            }
            idle(gaps.row_gap);
        }
        idle(gaps.image_gap);
        run.beat_cycle.push_back(std::move(beats));
    }
    idle(64);  // drain
    run.cycles = cycle;
    top->final();
    return run;
}

struct Outcome {
    std::size_t compared = 0;  // key points whose values agree (their cycles are checked)
    int value_failures = 0, cycle_failures = 0;
    std::vector<long long> delays;  // per compared key point: emission - completing beat
};

// Streams the images and checks (a) and (b); the caller asserts on the outcome.
template <typename Top = Model>
Outcome check(const std::vector<ImageU8>& images, const ExtractorParams& params, const Gaps& gaps,
              const char* what) {
    struct Expected {
        std::size_t image;
        Feature f;
    };
    std::vector<Expected> expected;
    for (std::size_t i = 0; i < images.size(); ++i) {
        for (const Feature& f : extract(images[i], params)) expected.push_back({i, f});
    }
    const StreamRun run = stream<Top>(images, params, gaps);
    EXPECT_EQ(run.records.size(), expected.size()) << what << ": records emitted";
    Outcome o;
    const std::size_t n = std::min(run.records.size(), expected.size());
    for (std::size_t k = 0; k < n; ++k) {
        const Emitted& e = run.records[k];
        const Feature& f = expected[k].f;
        if (e.x != f.x || e.y != f.y || !(e.descriptor == f.descriptor)) {
            if (++o.value_failures <= 5) {
                ADD_FAILURE() << what << ": record " << k << " of image " << expected[k].image
                              << " is (" << e.x << "," << e.y << ") " << e.descriptor.hex()
                              << ", extract() has (" << f.x << "," << f.y << ") "
                              << f.descriptor.hex();
            }
            continue;
        }
        ++o.compared;
        const std::uint64_t beat =
            run.beat_cycle[expected[k].image][static_cast<std::size_t>(f.y + kReach) *
                                                  static_cast<std::size_t>(images[0].width) +
                                              static_cast<std::size_t>(f.x + kReach)];
        o.delays.push_back(static_cast<long long>(e.cycle) - static_cast<long long>(beat));
        if (e.cycle != beat + kPipelineCycles) ++o.cycle_failures;
    }
    EXPECT_EQ(o.value_failures, 0) << what;
    std::printf(
        "  %s: %zu images, %zu of %zu key points agree in value, %d off the cycle "
        "contract, %llu cycles\n",
        what, images.size(), o.compared, expected.size(), o.cycle_failures,
        static_cast<unsigned long long>(run.cycles));
    return o;
}

// The contract check: values (in check()) and every emission cycle.
template <typename Top = Model>
std::size_t contract_check(const std::vector<ImageU8>& images, const ExtractorParams& params,
                           const Gaps& gaps, const char* what) {
    const Outcome o = check<Top>(images, params, gaps, what);
    EXPECT_EQ(o.cycle_failures, 0) << what << ": key points not emitted " << kPipelineCycles
                                   << " cycles after the beat of pixel (x + 28, y + 28)";
    return o.compared;
}

std::vector<ImageU8> scene_images(int frames, int width = kWidth, int height = kHeight) {
    SceneParams p;
    p.width = width;
    p.height = height;
    p.frames = frames;
    const SceneGenerator scene(p);
    std::vector<ImageU8> out;
    for (int k = 0; k < frames; ++k) {
        SceneFrame f = scene.render(k, false);
        out.push_back(std::move(f.left));
        out.push_back(std::move(f.right));
    }
    return out;
}

// A 640x480 opencv-doc image averaged over 4x4 blocks to 160x120 (as the match executor's test).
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

[[maybe_unused]] std::vector<ImageU8> opencv_images() {
    std::vector<ImageU8> out;
    const std::string dir = BINOFEAT_DATA;
    for (const char* n : {"01", "02", "03", "04", "05"}) {
        out.push_back(shrink(load_grey(dir + "/left" + n + ".jpg")));
        out.push_back(shrink(load_grey(dir + "/right" + n + ".jpg")));
    }
    return out;
}

#ifndef BINOFEAT_INJECT_EXTRA_STAGE
TEST(RtlFeatureExtractor, SceneContractCheck) {
    EXPECT_GT(contract_check(scene_images(4), ExtractorParams{}, Gaps{}, "scene, 4 frames"), 0u);
}

TEST(RtlFeatureExtractor, OpencvDocContractCheck) {
    EXPECT_GT(
        contract_check(opencv_images(), ExtractorParams{}, Gaps{}, "opencv-doc left/right 01..05"),
        0u);
}

TEST(RtlFeatureExtractor, LowThresholdContractCheck) {
    ExtractorParams p;
    p.threshold = 2.0;
    EXPECT_GT(contract_check(scene_images(2), p, Gaps{}, "scene, threshold 2"), 100u);
    p.threshold = 20.0;
    std::vector<ImageU8> images = opencv_images();
    images.resize(4);
    EXPECT_GT(contract_check(images, p, Gaps{}, "opencv-doc 01..02, threshold 20"), 0u);
}

TEST(RtlFeatureExtractor, IdleGapsContractCheck) {
    std::vector<ImageU8> images = scene_images(1);
    const std::vector<ImageU8> opencv = opencv_images();
    images.push_back(opencv[0]);
    images.push_back(opencv[1]);
    Gaps g;
    g.beat_gap_max = 3;
    g.row_gap = 7;
    g.image_gap = 13;
    g.seed = 20161209;
    EXPECT_GT(
        contract_check(images, ExtractorParams{}, g, "idle gaps (beats 0..3, rows 7, images 13)"),
        0u);
    ExtractorParams p;
    p.threshold = 2.0;
    g.beat_gap_max = 1;
    g.row_gap = 0;
    g.image_gap = 0;
    EXPECT_GT(contract_check(scene_images(1), p, g, "idle gaps (beats 0..1), threshold 2"), 100u);
}

// A 21-bit integral word wraps at 160x120; box sums stay exact (algorithm.md), and the RTL's
// wrapping word gives extract()'s key points with integral_bits = 21.
TEST(RtlFeatureExtractor, NarrowIntegralWordContractCheck) {
    ExtractorParams p;
    p.fx.integral_bits = 21;
    std::vector<ImageU8> images = scene_images(1);
    const std::vector<ImageU8> opencv = opencv_images();
    images.insert(images.end(), opencv.begin(), opencv.begin() + 4);
    EXPECT_GT(contract_check<Vfeature_extractor_160x120_integral21>(images, p, Gaps{},
                                                                    "integral word of 21 bits"),
              0u);
}

// An image cut short (s_tuser of the next image after 70 of its 120 rows, then again after 29
// rows): its key points whose completing beat came are emitted on their cycles, the flags left in
// the FIFO are not, and the next image is extract()'s as if nothing had happened.
TEST(RtlFeatureExtractor, ImageCutShortContractCheck) {
    const std::vector<ImageU8> opencv = opencv_images();
    const std::vector<ImageU8> images{opencv[0], opencv[1], opencv[2], opencv[3]};
    const std::vector<int> rows{70, kHeight, 29, kHeight};
    std::vector<std::pair<std::size_t, Feature>> expected;
    for (std::size_t i = 0; i < images.size(); ++i) {
        for (const Feature& f : extract(images[i], ExtractorParams{})) {
            if (f.y + kReach < rows[i]) expected.emplace_back(i, f);
        }
    }
    const StreamRun run = stream<Model>(images, ExtractorParams{}, Gaps{}, rows);
    ASSERT_EQ(run.records.size(), expected.size());
    std::size_t first_image = 0;
    for (std::size_t k = 0; k < expected.size(); ++k) {
        const Emitted& e = run.records[k];
        const auto& [image, f] = expected[k];
        first_image += image == 0 ? 1 : 0;
        EXPECT_TRUE(e.x == f.x && e.y == f.y && e.descriptor == f.descriptor)
            << "record " << k << " of image " << image;
        const std::uint64_t beat =
            run.beat_cycle[image][static_cast<std::size_t>(f.y + kReach) * kWidth +
                                  static_cast<std::size_t>(f.x + kReach)];
        EXPECT_EQ(e.cycle, beat + kPipelineCycles) << "record " << k << " of image " << image;
    }
    EXPECT_GT(first_image, 0u);
    std::printf("  an image cut short: %zu key points compared (%zu of the cut image)\n",
                expected.size(), first_image);
}

// Another size: the line buffers' depth, the counters and the border follow WIDTH and HEIGHT.
TEST(RtlFeatureExtractor, OtherSizeContractCheck) {
    EXPECT_GT(contract_check<Vfeature_extractor_200x90>(scene_images(2, 200, 90), ExtractorParams{},
                                                        Gaps{}, "scene at 200x90, 2 frames"),
              0u);
    ExtractorParams p;
    p.threshold = 2.0;
    Gaps g;
    g.beat_gap_max = 2;
    g.row_gap = 3;
    EXPECT_GT(contract_check<Vfeature_extractor_200x90>(scene_images(1, 200, 90), p, g,
                                                        "scene at 200x90, threshold 2, idle gaps"),
              50u);
}
#else
// The injected register: the same records, each exactly one cycle after the contract's cycle.
TEST(RtlFeatureExtractor, TheCycleCheckCatchesOneExtraStage) {
    const Outcome o = check(scene_images(2), ExtractorParams{}, Gaps{}, "scene, injected stage");
    EXPECT_GT(o.compared, 0u);
    EXPECT_EQ(o.cycle_failures, static_cast<int>(o.compared));
    for (const long long d : o.delays) EXPECT_EQ(d, static_cast<long long>(kPipelineCycles) + 1);
}

// The regular contract check, which must fail on the injected model (CTest WILL_FAIL).
TEST(RtlFeatureExtractor, SceneContractCheck) {
    contract_check(scene_images(2), ExtractorParams{}, Gaps{}, "scene, injected stage");
}
#endif

}  // namespace
}  // namespace binofeat::rtl_test
