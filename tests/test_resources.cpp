// The FPGA resource model (models/common/resources.hpp): BRAM packing on hand cases, the paper's
// Table 1 at the paper preset, and that every figure moves with the size that dimensions it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/resources.hpp"
#include "io/params.hpp"
#include "soc_config.hpp"
#include "synthesized.hpp"

namespace binofeat::model {
namespace {

// configs/paper.cfg, read through the simulator's own parameter table.
SocConfig paper_preset() {
    SocConfig c;
    ParamTable t;
    register_params(t, c);
    t.load_file(BINOFEAT_SOURCE_DIR "/configs/paper.cfg");
    return c;
}

// The paper's Table 1 (XC7Z045, 640x480).
const Resources kDetector{10878, 5702, 18435, 26, 160};
const Resources kDescriptor{3097, 2281, 9272, 68, 0};
const Resources kMatcher{3479, 26, 2134, 22.5, 0};
// The match-core count that reproduces the matcher row (docs/resources.md).
constexpr int kPaperMatchCores = 6;

double rel(double model, double paper) {
    return paper == 0 ? (model == 0 ? 0 : 1) : model / paper - 1;
}
double worst(const Resources& m, const Resources& p) {
    return std::max({std::abs(rel(m.lut, p.lut)), std::abs(rel(m.lutram, p.lutram)),
                     std::abs(rel(m.ff, p.ff)), std::abs(rel(m.bram, p.bram)),
                     std::abs(rel(m.dsp, p.dsp))});
}
void expect_within(const Resources& m, const Resources& p, double tol, const std::string& what) {
    EXPECT_LE(std::abs(rel(m.lut, p.lut)), tol) << what << " LUT " << m.lut << " vs " << p.lut;
    EXPECT_LE(std::abs(rel(m.lutram, p.lutram)), tol)
        << what << " LUTRAM " << m.lutram << " vs " << p.lutram;
    EXPECT_LE(std::abs(rel(m.ff, p.ff)), tol) << what << " FF " << m.ff << " vs " << p.ff;
    EXPECT_LE(std::abs(rel(m.bram, p.bram)), tol) << what << " BRAM " << m.bram << " vs " << p.bram;
    EXPECT_LE(std::abs(rel(m.dsp, p.dsp)), tol) << what << " DSP " << m.dsp << " vs " << p.dsp;
}

TEST(Bram36, HandCases) {
    EXPECT_DOUBLE_EQ(bram36_for(1024, 148), 4.5);  // 4 x 1Kx36 + 1 x 1Kx18: a section
    EXPECT_DOUBLE_EQ(bram36_for(640, 27), 1.0);    // 640 > 512: 1Kx36 (or 1Kx18 + 2Kx9)
    EXPECT_DOUBLE_EQ(bram36_for(512, 72), 1.0);    // SDP 512x72
    EXPECT_DOUBLE_EQ(bram36_for(512, 36), 0.5);    // RAMB18 SDP 512x36
    EXPECT_DOUBLE_EQ(bram36_for(16384, 1), 0.5);   // RAMB18 16Kx1
    EXPECT_DOUBLE_EQ(bram36_for(640, 15), 0.5);    // 1Kx18
    EXPECT_DOUBLE_EQ(bram36_for(640, 48), 1.5);    // 1Kx36 + 1Kx18
    EXPECT_DOUBLE_EQ(bram36_for(1920, 27), 1.5);   // 2Kx18 + 2Kx9
    EXPECT_DOUBLE_EQ(bram36_for(513, 72), 2.0);    // one word too deep for 512x72
    EXPECT_DOUBLE_EQ(bram36_for(32768, 1), 1.0);
    EXPECT_DOUBLE_EQ(bram36_for(65536, 1), 2.0);  // cascaded in depth
    EXPECT_DOUBLE_EQ(bram36_for(1, 1), 0.5);
    EXPECT_DOUBLE_EQ(bram36_for(0, 8), 0.0);
    EXPECT_DOUBLE_EQ(bram36_for(1280, 8), 0.5);  // capture FIFO: 2Kx9
    EXPECT_DOUBLE_EQ(bram36_for(512, 64), 1.0);  // Tx FIFO
}

TEST(Device, Xc7z045) {
    const Device d = xc7z045();
    EXPECT_EQ(d.part, "XC7Z045");
    EXPECT_EQ(d.capacity.lut, 218600);
    EXPECT_EQ(d.capacity.lutram, 70400);
    EXPECT_EQ(d.capacity.lut - d.capacity.lutram, 148200);  // the paper's "LUT as logic"
    EXPECT_EQ(d.capacity.ff, 437200);
    EXPECT_EQ(d.capacity.bram, 545);
    EXPECT_EQ(d.capacity.dsp, 900);
}

TEST(Blocks, NamesInOrder) {
    const auto b = estimate_resources(paper_preset());
    const std::vector<std::string> names = {"capture_L",
                                            "capture_R",
                                            "rectifier",
                                            "feature_extractor.detector",
                                            "feature_extractor.descriptor",
                                            "multi_buffer",
                                            "match_executor",
                                            "tx_fifo",
                                            "dma"};
    ASSERT_EQ(b.size(), names.size());
    for (std::size_t i = 0; i < names.size(); ++i) {
        EXPECT_EQ(b[i].block, names[i]);
        EXPECT_FALSE(b[i].basis.empty());
        EXPECT_EQ(b[i].basis.find('\n'), std::string::npos);
    }
    SocConfig mono = paper_preset();
    mono.mode = "monocular";
    EXPECT_THROW(find_block(estimate_resources(mono), "capture_R"), std::out_of_range);
}

TEST(Table1, DetectorAndDescriptorAtThePreset) {
    const auto b = estimate_resources(paper_preset());
    expect_within(find_block(b, "feature_extractor.detector").r, kDetector, 0.10, "detector");
    expect_within(find_block(b, "feature_extractor.descriptor").r, kDescriptor, 0.10, "descriptor");
    EXPECT_EQ(find_block(b, "feature_extractor.detector").r.dsp, 160);  // 8 cores x 20
    EXPECT_DOUBLE_EQ(matcher(b).bram, 22.5);                            // 5 x (4 x 1Kx36 + 1Kx18)
    EXPECT_EQ(matcher(b).dsp, 0);
}

TEST(Table1, MatcherRowIsReproducedBySixCores) {
    SocConfig c = paper_preset();
    int best = 0;
    double best_err = 1e9;
    for (int n = 1; n <= 16; ++n) {
        c.match_executor.cores = n;
        const double e = worst(matcher(estimate_resources(c)), kMatcher);
        if (e < best_err) {
            best_err = e;
            best = n;
        }
    }
    EXPECT_EQ(best, kPaperMatchCores);
    c.match_executor.cores = kPaperMatchCores;
    expect_within(matcher(estimate_resources(c)), kMatcher, 0.10, "matcher");
    // At the preset's 8 cores the logic is larger than the paper's: its design had fewer.
    const Resources at8 = matcher(estimate_resources(paper_preset()));
    EXPECT_GT(at8.lut, kMatcher.lut * 1.10);
    EXPECT_GT(at8.ff, kMatcher.ff);
    EXPECT_DOUBLE_EQ(at8.bram, kMatcher.bram);
}

TEST(Scaling, MoreMatchCoresMoreLogic) {
    SocConfig c = paper_preset();
    const Resources a = matcher(estimate_resources(c));
    c.match_executor.cores *= 2;
    const Resources b = matcher(estimate_resources(c));
    EXPECT_GT(b.lut, a.lut);
    EXPECT_GT(b.ff, a.ff);
    EXPECT_EQ(b.bram, a.bram);
}

TEST(Scaling, SectionSizeDoublesMultiBufferBram) {
    SocConfig c = paper_preset();
    const double a = find_block(estimate_resources(c), "multi_buffer").r.bram;
    c.algo.max_records = 2048;
    const double b = find_block(estimate_resources(c), "multi_buffer").r.bram;
    // Twice the records in twice the BRAM, but for the 4 bits past 144: at either depth they
    // take one 18 Kb block per section (1Kx18, then 2Kx9), so 22.5 becomes 42.5, not 45.
    EXPECT_DOUBLE_EQ(a, 5 * 4.5);
    EXPECT_DOUBLE_EQ(b, 5 * (2 * 4.0 + 0.5));
    EXPECT_GT(b, 1.8 * a);
    c.algo.max_records = 4096;
    EXPECT_DOUBLE_EQ(find_block(estimate_resources(c), "multi_buffer").r.bram, 5 * (16 + 0.5));
}

TEST(Scaling, WiderImageMoreLineBufferBram) {
    auto line_brams = [](const SocConfig& c) {
        const auto b = estimate_resources(c);
        return find_block(b, "feature_extractor.detector").r.bram +
               find_block(b, "feature_extractor.descriptor").r.bram +
               find_block(b, "rectifier").r.bram;
    };
    SocConfig c = paper_preset();
    const double at640 = line_brams(c);
    c.width = 1024;
    const double at1024 = line_brams(c);
    c.width = 320;
    const double at320 = line_brams(c);
    EXPECT_GT(at1024, at640);
    EXPECT_LT(at320, at640);
}

// soc.coordinate_bits widens every register and mux a record or a result crosses; the sections
// keep their block RAM up to 13 bits (128 + 26 = 154 bits: 4 x 36 + an 18-bit half), and the
// synthesized RTL (10-bit) is then another design point.
TEST(Scaling, CoordinateBitsWidenTheRecordAndTheMatcher) {
    SocConfig c = paper_preset();
    const auto at10 = estimate_resources(c);
    for (const std::string& block : synthesized_blocks())
        EXPECT_TRUE(synthesized_figures(block, c)["same_design_point"].get<bool>()) << block;
    c.coordinate_bits = 11;
    const auto at11 = estimate_resources(c);
    // Two more record bits in each of the three readers' registers (RP, RL, RR).
    const Resources mb10 = find_block(at10, "multi_buffer").r,
                    mb11 = find_block(at11, "multi_buffer").r;
    EXPECT_DOUBLE_EQ(mb10.ff + 3 * 2, mb11.ff);
    EXPECT_GT(mb11.lut, mb10.lut);
    EXPECT_DOUBLE_EQ(mb10.bram, mb11.bram);
    EXPECT_NE(std::string::npos, find_block(at11, "multi_buffer").basis.find("x 150 b"));
    // The descriptor's record register.
    EXPECT_DOUBLE_EQ(find_block(at10, "feature_extractor.descriptor").r.ff + 2,
                     find_block(at11, "feature_extractor.descriptor").r.ff);
    const Resources me10 = find_block(at10, "match_executor").r,
                    me11 = find_block(at11, "match_executor").r;
    EXPECT_GT(me11.ff, me10.ff);
    EXPECT_GT(me11.lut, me10.lut);
    EXPECT_NE(std::string::npos, find_block(at11, "match_executor").basis.find("150-bit A"));
    for (const std::string& block : synthesized_blocks())
        EXPECT_FALSE(synthesized_figures(block, c)["same_design_point"].get<bool>()) << block;
    c.coordinate_bits = 13;
    EXPECT_DOUBLE_EQ(mb10.bram, find_block(estimate_resources(c), "multi_buffer").r.bram);
}

TEST(Scaling, TwoExtractorsDoubleTheDatapath) {
    SocConfig c = paper_preset();
    const auto one = estimate_resources(c);
    c.feature_extractor.count = 2;
    const auto two = estimate_resources(c);
    for (const char* name : {"feature_extractor.detector", "feature_extractor.descriptor"}) {
        const Resources& a = find_block(one, name).r;
        const Resources& b = find_block(two, name).r;
        EXPECT_DOUBLE_EQ(b.lut, 2 * a.lut) << name;
        EXPECT_DOUBLE_EQ(b.lutram, 2 * a.lutram) << name;
        EXPECT_DOUBLE_EQ(b.ff, 2 * a.ff) << name;
        EXPECT_DOUBLE_EQ(b.bram, 2 * a.bram) << name;
        EXPECT_DOUBLE_EQ(b.dsp, 2 * a.dsp) << name;
    }
    // Two rectifier lanes: line buffer and DSPs doubled.
    EXPECT_DOUBLE_EQ(find_block(two, "rectifier").r.bram, 2 * find_block(one, "rectifier").r.bram);
    EXPECT_DOUBLE_EQ(find_block(two, "rectifier").r.dsp, 2 * find_block(one, "rectifier").r.dsp);
}

TEST(Rectifier, WhereTheMapLives) {
    SocConfig c = paper_preset();
    const double identity = find_block(estimate_resources(c), "rectifier").r.bram;
    c.rectifier.calib = "configs/opencv_stereo_calib.yml";  // only its presence matters here
    const double ddr = find_block(estimate_resources(c), "rectifier").r.bram;
    EXPECT_DOUBLE_EQ(ddr - identity, bram36_for(4 * 640, 30));  // the LUT FIFO, 30-bit entries
    c.feature_extractor.count = 2;
    EXPECT_DOUBLE_EQ(find_block(estimate_resources(c), "rectifier").r.bram, 2 * ddr);
    c.feature_extractor.count = 1;
    c.rectifier.map = "lut_bram";
    const auto blocks = estimate_resources(c);
    const double bram = find_block(blocks, "rectifier").r.bram;
    EXPECT_GT(bram * 36864, 18e6);  // two 640x480 tables of 30-bit entries: 18.4 Mb
    EXPECT_GE(bram, 2 * 640.0 * 480 * 30 / 36864);
    const auto over = exceeded(total(blocks), xc7z045());
    EXPECT_NE(std::find(over.begin(), over.end(), "bram"), over.end());
    EXPECT_TRUE(exceeded(total(estimate_resources(paper_preset())), xc7z045()).empty());
}

TEST(Datapath, DspFollowsTheIntegralWord) {
    SocConfig c = paper_preset();
    const double wide = find_block(estimate_resources(c), "feature_extractor.detector").r.dsp;
    c.width = 128;
    c.height = 96;  // 22-bit integral word
    const double narrow = find_block(estimate_resources(c), "feature_extractor.detector").r.dsp;
    EXPECT_LT(narrow, wide);
    EXPECT_GE(narrow, 8 * 6);  // at least one slice per multiply
}

TEST(Totals, SumOfBlocks) {
    const auto b = estimate_resources(paper_preset());
    Resources sum;
    for (const auto& x : b) sum += x.r;
    const Resources t = total(b);
    EXPECT_DOUBLE_EQ(t.lut, sum.lut);
    EXPECT_DOUBLE_EQ(t.ff, sum.ff);
    EXPECT_DOUBLE_EQ(t.bram, sum.bram);
    SocConfig mono = paper_preset();
    mono.mode = "monocular";
    EXPECT_LT(find_block(estimate_resources(mono), "match_executor").r.lut,
              find_block(b, "match_executor").r.lut);  // no stereo cores
}

// The matcher variants cost what they add: the ratio test a second-best register and its
// arithmetic per core, the left-right check a table of best-left indices.
TEST(Scaling, MatcherVariantsCostLogicAndATable) {
    const SocConfig base = paper_preset();
    SocConfig ratio = base, lr = base;
    ratio.algo.match.ratio_percent = 80;
    lr.algo.match.left_right = true;
    const Resources b = find_block(estimate_resources(base), "match_executor").r;
    const Resources r = find_block(estimate_resources(ratio), "match_executor").r;
    const Resources l = find_block(estimate_resources(lr), "match_executor").r;
    EXPECT_GT(r.lut, b.lut);
    EXPECT_GT(r.ff, b.ff);
    EXPECT_GT(l.bram, b.bram);
    EXPECT_DOUBLE_EQ(r.bram, b.bram);
}

}  // namespace
}  // namespace binofeat::model
