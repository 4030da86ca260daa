// Reference-algorithm speed, beside OpenCV ORB on the same image in the same run
// (docs/benchmarks.md). Google Benchmark reports the median over repetitions; compare ratios, not
// absolute times.
#include <benchmark/benchmark.h>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "algorithm/extractor.hpp"
#include "algorithm/match.hpp"
#include "io/io.hpp"

using namespace binofeat;

namespace {

const ImageU8& image() {
    static const ImageU8 img = load_grey(std::string(BINOFEAT_DATA) + "/left01.jpg");
    return img;
}

void BM_ExtractFixed(benchmark::State& state) {
    ExtractorParams p;
    std::size_t n = 0;
    for (auto _ : state) {
        auto f = extract(image(), p);
        n = f.size();
        benchmark::DoNotOptimize(f.data());
    }
    state.counters["features"] = static_cast<double>(n);
}
BENCHMARK(BM_ExtractFixed)->Unit(benchmark::kMillisecond);

// The one-pixel-at-a-time reference kernels (Extractor::Kernels::Reference), for the ratio.
void BM_ExtractFixedReference(benchmark::State& state) {
    ExtractorParams p;
    for (auto _ : state) {
        auto f = extract(image(), p, default_brief_pattern(), Extractor::Kernels::Reference);
        benchmark::DoNotOptimize(f.data());
    }
}
BENCHMARK(BM_ExtractFixedReference)->Unit(benchmark::kMillisecond);

void BM_ExtractFloat(benchmark::State& state) {
    ExtractorParams p;
    p.datapath = Datapath::Float;
    for (auto _ : state) {
        auto f = extract(image(), p);
        benchmark::DoNotOptimize(f.data());
    }
}
BENCHMARK(BM_ExtractFloat)->Unit(benchmark::kMillisecond);

void BM_OrbDetectAndCompute(benchmark::State& state) {
    const cv::Mat m(image().height, image().width, CV_8U,
                    const_cast<std::uint8_t*>(image().data.data()));
    auto orb = cv::ORB::create(1000);
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    for (auto _ : state) {
        orb->detectAndCompute(m, cv::noArray(), kps, desc);
        benchmark::DoNotOptimize(desc.data);
    }
    state.counters["features"] = static_cast<double>(kps.size());
}
BENCHMARK(BM_OrbDetectAndCompute)->Unit(benchmark::kMillisecond);

void BM_Match1024x1024(benchmark::State& state) {
    std::mt19937_64 rng(1);
    std::vector<Feature> a(1024), b(1024);
    for (auto* v : {&a, &b}) {
        for (auto& f : *v) f.descriptor = {rng(), rng()};
    }
    MatchParams p;
    for (auto _ : state) {
        auto m = match_all(a, b, MatchKind::Trace, 0, p);
        benchmark::DoNotOptimize(m.data());
    }
    state.counters["ns_per_pair"] = benchmark::Counter(
        static_cast<double>(a.size() * b.size()),
        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Match1024x1024)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
