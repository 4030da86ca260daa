// Every figure a run writes is described (models/common/figures.hpp): runs over the regimes that
// make each part of stats.json appear (DDR3 and ideal memory, a real map from DDR and on chip,
// two extractors, monocular, free-running cameras that overwrite, a full result ring, check
// mode, the VCD, --accuracy) and checks that each value of their stats.json has a figure with a
// unit and a description; that stats_schema.json beside it is the registry; that --list-stats
// prints it; and that docs/reading_results.md lists it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "common/figures.hpp"
#include "program.hpp"
#include "soc_config.hpp"

using binofeat::test::slurp;
using nlohmann::json;

namespace binofeat::model {
namespace {

const std::string kSim = BINOFEAT_BINARY_DIR "/binofeat-sim";
const std::string kCalib =
    " --set rectifier.calib=" BINOFEAT_SOURCE_DIR "/configs/opencv_stereo_calib.yml";
const std::string kSmall = " --set soc.width=160 --set soc.height=120";

FigureRegistry registry() {
    FigureRegistry r;
    register_figures(r, SocConfig{});
    return r;
}

json run(const std::string& dir, const std::string& args) {
    std::system(("rm -rf " + dir).c_str());
    std::system((kSim + " --quiet --out " + dir + " " + args + " >/dev/null 2>&1").c_str());
    const std::string text = slurp(dir + "/stats.json");
    return text.empty() ? json() : json::parse(text);
}

TEST(Figures, EveryFigureOfEveryRegimeIsDescribed) {
    const FigureRegistry figures = registry();
    const std::vector<std::pair<std::string, std::string>> regimes = {
        {"fig_paper", "--frames 4 --vcd --accuracy" + kSmall},
        {"fig_calib", "--frames 2" + kCalib},
        {"fig_bram", "--frames 2 --set rectifier.map=lut_bram" + kCalib},
        {"fig_two", "--frames 3 --set feature_extractor.count=2" + kSmall},
        {"fig_mono_ideal", "--frames 3 --set soc.mode=monocular --set ddr.model=ideal" + kSmall},
        {"fig_free",
         "--frames 8 --set camera.mode=free_running --set frame_buffers.banks=3 "
         "--set frame_buffers.policy=overwrite_oldest" +
             kSmall},
        {"fig_ring",
         "--frames 3 --set dma.ring_bytes=256 --set arm.per_result_cycles=10000 "
         "--set algo.threshold=5" +
             kSmall},
        {"fig_check", "--frames 3 --set soc.check_mode=true" + kSmall},
        {"fig_ethernet", "--frames 4 --set ethernet.rate_mbps=10 --set algo.threshold=5" + kSmall}};
    std::set<std::string> used;
    for (const auto& [dir, args] : regimes) {
        const json stats = run(dir, args);
        ASSERT_TRUE(stats.is_object()) << dir << ": no stats.json (" << args << ")";
        for (const std::string& path : figures.undescribed(stats, {"config"}))
            ADD_FAILURE() << dir << ": " << path << " is not described";
        const json schema = json::parse(slurp(dir + "/stats_schema.json"));
        EXPECT_TRUE(json::parse(figures.schema().dump()) == schema) << dir << "/stats_schema.json";
    }
    for (const Figure& f : figures.figures()) {
        EXPECT_FALSE(f.description.empty()) << f.path;
        EXPECT_FALSE(f.block.empty()) << f.path;
    }
}

// A figure nobody describes is found, and one described twice is refused: the check above can
// fail.
TEST(Figures, TheCheckFindsWhatIsNotDescribed) {
    const FigureRegistry figures = registry();
    const json stats = {{"fps", 1.0},
                        {"stages", {{"rectifier", {{"busy_cycles", 3}}}}},
                        {"counters", {{"made_up.counter", 2}}},
                        {"frames", {{{"frame", 0}}}}};
    EXPECT_EQ(std::vector<std::string>{"counters.made_up.counter"}, figures.undescribed(stats));
    ASSERT_NE(nullptr, figures.find("stages.rectifier.read.busy_cycles"));
    EXPECT_EQ("rectifier", figures.find("stages.rectifier.read.busy_cycles")->block);
    EXPECT_EQ("cycles", figures.find("stages.match_executor.busy_cycles")->unit);
    FigureRegistry twice = registry();
    EXPECT_THROW(twice.add("fps", "fps", "again", "soc"), std::logic_error);
}

// --list-stats prints the registry, and docs/reading_results.md's list is its output.
TEST(Figures, ListStatsAndTheDocAreTheRegistry) {
    ASSERT_EQ(0, WEXITSTATUS(std::system((kSim + " --list-stats > fig_list.txt").c_str())));
    EXPECT_EQ(registry().describe(), slurp("fig_list.txt"));
    const std::string doc = slurp(BINOFEAT_SOURCE_DIR "/docs/reading_results.md");
    const std::string open = "<!-- list-stats -->\n```\n";
    const std::size_t at = doc.find(open), close = doc.find("```", at + open.size());
    ASSERT_NE(std::string::npos, at) << "docs/reading_results.md has no list-stats block";
    EXPECT_EQ(slurp("fig_list.txt"), doc.substr(at + open.size(), close - at - open.size()))
        << "regenerate docs/reading_results.md's list with build/binofeat-sim --list-stats";
}

}  // namespace
}  // namespace binofeat::model
