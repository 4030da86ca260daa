// Nothing lost, nothing silently wrong (issue 10), through binofeat-sim as a user runs it:
// - the catalogue of bad inputs: each ends in one line on stderr, exit 2, and an output
//   folder exactly as it was (an earlier run's files and a user's file untouched, nothing
//   left beside it);
// - SIGINT / SIGTERM stop at a frame boundary with a complete set marked "interrupted"
//   (exit 130 / 143); a second signal stops at once and leaves the folder as it was; a signal
//   at any moment leaves either the old set or a whole new one, never a mix;
// - the trace is written while the run goes on and no change arrives after its time was
//   written, in every regime.
#include <dirent.h>
#include <glob.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>

#include "program.hpp"

using binofeat::test::exists;
using binofeat::test::lines;
using binofeat::test::slurp;
using nlohmann::json;

namespace {

const std::string kSim = BINOFEAT_BINARY_DIR "/binofeat-sim";
const std::string kData = BINOFEAT_DATA;
const std::string kSource = BINOFEAT_SOURCE_DIR;
const std::string kSmall = "--config " BINOFEAT_SOURCE_DIR "/configs/small.cfg ";

void write_file(const std::string& path, const std::string& content) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
}

// Every file in `dir` with its content ("" if the folder does not exist).
std::map<std::string, std::string> folder(const std::string& dir) {
    std::map<std::string, std::string> files;
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d)) {
            const std::string name = e->d_name;
            if (name != "." && name != "..") files[name] = slurp(dir + "/" + name);
        }
        closedir(d);
    }
    return files;
}

// Entries of the working directory left by a run's staging ("." + name + ".binofeat-").
std::vector<std::string> staging_left(const std::string& name) {
    std::vector<std::string> left;
    if (DIR* d = opendir(".")) {
        while (dirent* e = readdir(d)) {
            const std::string n = e->d_name;
            if (n.rfind("." + name + ".binofeat-", 0) == 0) left.push_back(n);
        }
        closedir(d);
    }
    return left;
}

// An output folder holding an earlier run's set and a user's file.
void earlier_run(const std::string& dir) {
    std::system(("rm -rf " + dir).c_str());
    ASSERT_EQ(0, std::system((kSim + " --quiet " + kSmall + "--frames 2 --vcd --out " + dir +
                              " >/dev/null 2>&1")
                                 .c_str()));
    write_file(dir + "/notes.txt", "the user's own notes\n");
}

// OpenBLAS's pthread build (scripts/setup.sh installs it): preloaded, it starts its worker
// threads from its constructor, before main, with every signal unblocked. "" if it is missing.
std::string openblas_pthread() {
    glob_t g{};
    std::string path;
    if (glob("/usr/lib/*/openblas-pthread/libopenblas.so.0", 0, nullptr, &g) == 0)
        path = g.gl_pathv[0];
    globfree(&g);
    return path;
}

// What start() preloads into binofeat-sim ("" nothing).
std::string g_preload;

// Starts binofeat-sim with `args` (split at spaces), stdout and stderr to `log`.
pid_t start(const std::string& args, const std::string& log) {
    std::vector<std::string> words = {kSim};
    std::istringstream in(args);
    for (std::string w; in >> w;) words.push_back(w);
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char*> argv;
        for (auto& w : words) argv.push_back(w.data());
        argv.push_back(nullptr);
        FILE* f = std::fopen(log.c_str(), "w");
        dup2(fileno(f), STDOUT_FILENO);
        dup2(fileno(f), STDERR_FILENO);
        if (!g_preload.empty()) {
            setenv("LD_PRELOAD", g_preload.c_str(), 1);
            // A sanitized build's runtime must otherwise come first in the library list.
            const char* asan = std::getenv("ASAN_OPTIONS");
            const std::string options = std::string(asan ? asan : "") + (asan && *asan ? ":" : "") +
                                        "verify_asan_link_order=0";
            setenv("ASAN_OPTIONS", options.c_str(), 1);
        }
        execv(kSim.c_str(), argv.data());
        _exit(127);
    }
    return pid;
}

int wait_exit(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    // Killed by a signal: its negative number, never mistaken for the exit code 128 + N.
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// The frames a CSV's rows name.
std::set<int> csv_frames(const std::string& path) {
    std::set<int> f;
    const auto rows = lines(path);
    for (std::size_t i = 1; i < rows.size(); ++i) f.insert(std::stoi(rows[i]));
    return f;
}

// A set is whole: stats.json parses, and the CSVs and the capture end with what it counts.
void expect_whole_set(const std::string& dir, const std::string& why) {
    const json js = json::parse(slurp(dir + "/stats.json"), nullptr, false);
    ASSERT_FALSE(js.is_discarded()) << why << ": stats.json";
    const std::string csv = slurp(dir + "/matches.csv");
    EXPECT_EQ(js["matches"].get<long>(), std::count(csv.begin(), csv.end(), '\n') - 1) << why;
    EXPECT_EQ(0u, slurp(dir + "/features.csv").find("frame,camera,")) << why;
    EXPECT_TRUE(exists(dir + "/ethernet.pcap")) << why;
    EXPECT_TRUE(exists(dir + "/config.cfg")) << why;
}

}  // namespace

// The bad inputs of issue 10's catalogue that binofeat-sim itself meets: one line, exit 2,
// the output folder as it was.
TEST(BadInput, EachIsOneLineAndLeavesTheOutputFolderAsItWas) {
    const std::string jpg = slurp(kData + "/left01.jpg");
    ASSERT_GT(jpg.size(), 10000u);
    write_file("bad_truncated.jpg", jpg.substr(0, jpg.size() * 6 / 10));
    std::string corrupt = jpg;
    for (std::size_t i = corrupt.size() / 2; i < corrupt.size() / 2 + 64; ++i) corrupt[i] = '\xff';
    write_file("bad_corrupt.jpg", corrupt);
    write_file("bad_empty.avi", "");
    const std::string calib = slurp(kSource + "/configs/opencv_stereo_calib.yml");
    ASSERT_NE(std::string::npos, calib.find("M1")) << "the shipped calibration names M1";
    // M1's data with NaN, then all zeros; T's x huge.
    auto edit_matrix = [&](const std::string& name, const std::string& data) {
        std::string c = calib;
        const auto at = c.find(name + ":");
        const auto open = c.find('[', at), close = c.find(']', at);
        return c.replace(open + 1, close - open - 1, data);
    };
    write_file("bad_nan.yml", edit_matrix("M1", " .nan, 0., 320., 0., 530., 240., 0., 0., 1. "));
    write_file("bad_zero.yml", edit_matrix("M1", " 0., 0., 0., 0., 0., 0., 0., 0., 0. "));
    write_file("bad_far.yml", edit_matrix("T", " 1e300, 0., 0. "));
    write_file("bad_dup.cfg", "soc.width = 160\nsoc.width = 320\n");
    // A config file of binary garbage: control bytes, NUL, escapes, a carriage return.
    {
        std::mt19937 rng(18);
        std::string garbage = "soc.width = 160\r\n\x1b[31mred\x1b[0m\r\x07\x00\x0b\x0c";
        garbage.push_back('\0');
        for (int i = 0; i < 4096; ++i) garbage.push_back(static_cast<char>(rng() & 0xff));
        write_file("bad_garbage.cfg", garbage);
        write_file("bad_cr.cfg", "soc.width = 160\rsoc.height = 120\n");
    }
    // Malformed baselines: each refused before the run.
    const std::string good_baseline = slurp(kSource + "/tests/baselines/small.json");
    ASSERT_NE(std::string::npos, good_baseline.find("\"figures\""));
    write_file("bad_baseline_number.json",
               "{\"figures\": {\"fps\": 162.76, \"status\": {\"value\": \"ok\"}}}");
    write_file("bad_baseline_empty.json", "{}");
    write_file("bad_baseline_array.json", "[1, 2]");
    write_file("bad_baseline_tolerance.json",
               "{\"figures\": {\"fps\": {\"value\": 1, \"tolerance\": \"loose\"}}}");
    write_file("bad_baseline_text.json", "fps = 162\n");
    std::system("rm -rf bad_baseline_folder.json && mkdir bad_baseline_folder.json");

    const std::string pair = "--left " + kData + "/left01.jpg --right " + kData + "/right01.jpg ";
    const std::string paper = "--config " + kSource + "/configs/paper.cfg ";
    const std::vector<std::string> cases = {
        // images and videos
        paper + "--left bad_truncated.jpg --right " + kData + "/right01.jpg",
        paper + "--left bad_corrupt.jpg --right " + kData + "/right01.jpg",
        "--image /nonexistent.png",
        "--video " + kData + "/left01.jpg",
        "--video bad_empty.avi",
        "--video /nonexistent.avi",
        // calibration
        paper + pair + "--set rect.calib=bad_nan.yml",
        paper + pair + "--set rect.calib=bad_zero.yml",
        paper + pair + "--set rect.calib=bad_far.yml",
        // configuration and options
        "--config bad_dup.cfg",
        "--config bad_garbage.cfg",
        "--config bad_cr.cfg",
        kSmall + "--frames 2 --baseline bad_baseline_number.json",
        kSmall + "--frames 2 --baseline bad_baseline_empty.json",
        kSmall + "--frames 2 --baseline bad_baseline_array.json",
        kSmall + "--frames 2 --baseline bad_baseline_tolerance.json",
        kSmall + "--frames 2 --baseline bad_baseline_text.json",
        kSmall + "--frames 2 --baseline bad_baseline_folder.json",
        kSmall + "--frames 2 --baseline /nonexistent.json",
        "--config /tmp",
        "--set soc.width=0xA0",
        "--frames 1e0",
        "--set me.cores=0",
        "--set soc.width=32 --set soc.height=32",
        "--set soc.width=1920 --set soc.height=1080",
        "--set soc.coordinate_bits=8",
        "--set soc.coordinate_bits=14",
        "--set soc.coordinate_bits=11 --set me.implementation=rtl",
        "--set soc.width=8192 --set soc.height=8192 --set soc.coordinate_bits=13 "
        "--set frame_buffers.banks=3",
        "--vcd-start 10",
        "--vcd --vcd-start 100 --vcd-end 50",
        "--vcd --vcd-blocks nope,ddr",
        kSmall + "--frames 4 --vcd --vcd-frames 5:6",
        kSmall + "--frames 2 --vcd --vcd-start 900000000",
        kSmall + "--frames 2 --write-baseline /proc/binofeat.json",
        paper + pair + "--vcd --vcd-frames 1",
        // the output folder itself
        "--out /proc/binofeat",
    };
    earlier_run("bad_out");
    const auto before = folder("bad_out");
    ASSERT_TRUE(before.count("stats.json") && before.count("trace.vcd") &&
                before.count("notes.txt"));
    for (const std::string& c : cases) {
        std::string err;
        const int rc = binofeat::test::run_program(kSim, "--quiet --out bad_out " + c, &err);
        EXPECT_EQ(2, rc) << c;
        EXPECT_EQ(0u, err.find("binofeat-sim: error: ")) << c << ": " << err;
        EXPECT_EQ(std::string::npos, err.find("(more lines)")) << "one line: " << c << ": " << err;
        for (const char ch : err)  // printable: no byte of a file echoed raw onto the terminal
            EXPECT_FALSE((static_cast<unsigned char>(ch) < 0x20 && ch != '\n') || ch == 0x7f)
                << c << ": " << err;
        EXPECT_TRUE(folder("bad_out") == before) << "the output folder changed: " << c;
        EXPECT_TRUE(staging_left("bad_out").empty()) << "staging left behind: " << c;
    }
}

// An error names what is wrong: the file, the field.
TEST(BadInput, MessagesNameTheFileAndTheField) {
    const std::string jpg = slurp(kData + "/left01.jpg");
    write_file("name_cut.jpg", jpg.substr(0, jpg.size() / 2));
    std::string err;
    binofeat::test::run_program(kSim,
                                "--quiet --out name_out --config " + kSource +
                                    "/configs/paper.cfg --left name_cut.jpg --right " + kData +
                                    "/right01.jpg",
                                &err);
    EXPECT_NE(std::string::npos, err.find("name_cut.jpg")) << err;
    binofeat::test::run_program(
        kSim, "--quiet --out name_out " + kSmall + "--frames 3 --vcd --vcd-frames 3", &err);
    EXPECT_NE(std::string::npos, err.find("--vcd-frames")) << err;
    EXPECT_NE(std::string::npos, err.find("3 frames")) << err;
}

// An image the records' coordinates cannot number, and a stereo check past them, are refused in
// one line naming both parameters and the width they need.
TEST(BadInput, ACoordinateWidthTooNarrowNamesTheWidthNeeded) {
    const std::pair<std::string, std::string> cases[] = {
        {"--set soc.width=1920 --set soc.height=1080",
         "soc.width=1920 needs soc.coordinate_bits >= 11 (records carry 10-bit coordinates)"},
        {"--set soc.height=300 --set soc.width=256 --set soc.coordinate_bits=8",
         "soc.height=300 needs soc.coordinate_bits >= 9 (records carry 8-bit coordinates)"},
        {"--set soc.width=8192 --set soc.coordinate_bits=12",
         "soc.width=8192 needs soc.coordinate_bits >= 13 (records carry 12-bit coordinates)"},
        {"--set algo.max_disparity=1024",
         "algo.max_disparity=1024 needs soc.coordinate_bits >= 11 (records carry 10-bit "
         "coordinates)"},
    };
    for (const auto& [args, message] : cases) {
        std::string err;
        EXPECT_EQ(2, binofeat::test::run_program(kSim, "--quiet --out width_out " + args, &err))
            << args;
        EXPECT_EQ("binofeat-sim: error: " + message, err) << args;
        EXPECT_FALSE(exists("width_out")) << args;
    }
}

// A symbolic --out is followed: the set is replaced inside the folder it names, the link stays a
// link, the user's file stays where it was, and nothing is left beside either (issue 18).
TEST(OutputFolder, ASymbolicLinkIsFollowedAndNothingElseIsTouched) {
    std::system("rm -rf link_parent && mkdir -p link_parent/elsewhere");
    earlier_run("link_parent/elsewhere/real");
    write_file("link_parent/elsewhere/neighbour.txt", "beside the folder\n");
    ASSERT_EQ(0, symlink("elsewhere/real", "link_parent/out"));
    const auto before = folder("link_parent/elsewhere/real");
    const auto beside = folder("link_parent/elsewhere");
    std::string err;
    ASSERT_EQ(0, binofeat::test::run_program(
                     kSim, "--quiet " + kSmall + "--frames 3 --out link_parent/out", &err))
        << err;
    struct stat st {};
    ASSERT_EQ(0, lstat("link_parent/out", &st));
    EXPECT_TRUE(S_ISLNK(st.st_mode)) << "the link was replaced";
    char target[256] = {};
    ASSERT_GT(readlink("link_parent/out", target, sizeof target - 1), 0);
    EXPECT_EQ(std::string("elsewhere/real"), target);
    const auto now = folder("link_parent/elsewhere/real");
    EXPECT_EQ(before.at("notes.txt"), now.at("notes.txt"));
    EXPECT_NE(before.at("stats.json"), now.at("stats.json")) << "the set was not replaced";
    EXPECT_FALSE(now.count("trace.vcd")) << "the earlier run's trace beside a new set";
    expect_whole_set("link_parent/elsewhere/real", "through the link");
    // Beside the folder and beside the link: as they were.
    const auto beside_now = folder("link_parent/elsewhere");
    EXPECT_EQ(beside.size(), beside_now.size());
    EXPECT_EQ(beside.at("neighbour.txt"), beside_now.at("neighbour.txt"));
    const auto parent = folder("link_parent");
    EXPECT_EQ(2u, parent.size()) << "only elsewhere/ and the link";
    // A link to nothing is refused in one line, and stays.
    ASSERT_EQ(0, symlink("no_such_folder", "link_parent/dangling"));
    EXPECT_EQ(2, binofeat::test::run_program(
                     kSim, "--quiet " + kSmall + "--frames 2 --out link_parent/dangling", &err));
    EXPECT_NE(std::string::npos, err.find("symbolic link")) << err;
    ASSERT_EQ(0, lstat("link_parent/dangling", &st));
    EXPECT_TRUE(S_ISLNK(st.st_mode));
    EXPECT_FALSE(exists("link_parent/no_such_folder"));
}

// The folder's own files are never removed or moved: a user's file named like a run's
// temporary stays, and a folder where a run writes a file is refused before the run.
TEST(OutputFolder, OnlyTheRunsOwnFilesAreReplaced) {
    earlier_run("own_out");
    write_file("own_out/.draft.tmp", "the user's own temporary\n");
    std::system("mkdir -p own_out/figures && echo plot > own_out/figures/a.txt");
    std::string err;
    ASSERT_EQ(0, binofeat::test::run_program(kSim, "--quiet " + kSmall + "--frames 2 --out own_out",
                                             &err))
        << err;
    EXPECT_EQ("the user's own temporary\n", slurp("own_out/.draft.tmp"));
    EXPECT_EQ("plot\n", slurp("own_out/figures/a.txt"));
    EXPECT_EQ("the user's own notes\n", slurp("own_out/notes.txt"));
    std::system("rm -f own_out/trace.vcd && mkdir own_out/trace.vcd");
    const auto before = folder("own_out");
    EXPECT_EQ(2, binofeat::test::run_program(
                     kSim, "--quiet " + kSmall + "--frames 2 --vcd --out own_out", &err));
    EXPECT_NE(std::string::npos, err.find("trace.vcd")) << err;
    EXPECT_TRUE(folder("own_out") == before);
}

// A full disk: the program names the file and says the disk is full; the output folder and an
// earlier baseline stay as they were (needs root, for a small tmpfs).
TEST(OutputFolder, AFullDiskNamesTheFileAndLosesNothing) {
    std::system("umount full_disk 2>/dev/null; rm -rf full_disk && mkdir full_disk");
    if (geteuid() != 0 ||
        std::system("mount -t tmpfs -o size=256k tmpfs full_disk 2>/dev/null") != 0)
        GTEST_SKIP() << "a small tmpfs cannot be mounted here (needs root)";
    struct Unmount {
        ~Unmount() { std::system("umount full_disk"); }
    } unmount;
    // An earlier baseline and an earlier set, then the disk filled to the last block.
    ASSERT_EQ(
        0,
        std::system(("cp " + kSource + "/tests/baselines/small.json full_disk/base.json").c_str()));
    const std::string baseline = slurp("full_disk/base.json");
    ASSERT_EQ(0, binofeat::test::run_program(
                     kSim, "--quiet " + kSmall + "--frames 1 --out full_disk/out"));
    write_file("full_disk/out/notes.txt", "the user's notes\n");
    const auto set = folder("full_disk/out");
    std::system("dd if=/dev/zero of=full_disk/filler bs=4k 2>/dev/null");
    std::string err;
    EXPECT_EQ(2, binofeat::test::run_program(kSim,
                                             "--quiet " + kSmall +
                                                 "--frames 2 --out full_out --write-baseline "
                                                 "full_disk/base.json",
                                             &err));
    EXPECT_NE(std::string::npos, err.find("full_disk/base.json")) << err;
    EXPECT_NE(std::string::npos, err.find("the disk is full")) << err;
    EXPECT_EQ(baseline, slurp("full_disk/base.json")) << "the earlier baseline was cut";
    EXPECT_FALSE(exists("full_out")) << "the run's set was written although it failed";
    EXPECT_EQ(2, binofeat::test::run_program(
                     kSim, "--quiet " + kSmall + "--frames 2 --out full_disk/out", &err));
    EXPECT_NE(std::string::npos, err.find("the disk is full")) << err;
    EXPECT_NE(std::string::npos, err.find("full_disk/out/")) << "names the file: " << err;
    EXPECT_TRUE(folder("full_disk/out") == set);
    std::system("rm -rf full_out");
}

// A video cut short plays up to the cut and says so: a warning line and stats.json's count.
TEST(Inputs, AVideoCutShortWarnsAndIsCounted) {
    {
        std::ifstream in(kData + "/vtest.avi", std::ios::binary);
        ASSERT_TRUE(in) << kData << "/vtest.avi (opencv-doc)";
        std::vector<char> head(400000);
        in.read(head.data(), static_cast<std::streamsize>(head.size()));
        std::ofstream("cut_short.avi", std::ios::binary).write(head.data(), in.gcount());
    }
    std::system("rm -rf cut_out");
    const std::string log = "cut_short.log";
    const int rc = std::system((kSim +
                                " --quiet --set soc.width=768 --set soc.height=576 --video "
                                "cut_short.avi --out cut_out >/dev/null 2>" +
                                log)
                                   .c_str());
    ASSERT_EQ(0, WEXITSTATUS(rc)) << slurp(log);
    const auto err = lines(log);
    ASSERT_EQ(1u, err.size()) << slurp(log);
    EXPECT_EQ(0u, err[0].find("binofeat-sim: warning: video 'cut_short.avi' ends after "))
        << err[0];
    const json js = json::parse(slurp("cut_out/stats.json"));
    EXPECT_EQ(1, js["inputs"]["truncated"].get<int>());
    EXPECT_GT(js["frames_processed"].get<int>(), 5);
    // The whole video says nothing.
    std::system("rm -rf cut_out");
    ASSERT_EQ(0, WEXITSTATUS(std::system((kSim + " --quiet --video " + kData +
                                          "/vtest.avi --set soc.width=768 --set soc.height=576 "
                                          "--frames 12 --out cut_out >/dev/null 2>" +
                                          log)
                                             .c_str())));
    EXPECT_EQ("", slurp(log));
    EXPECT_EQ(0, json::parse(slurp("cut_out/stats.json"))["inputs"]["truncated"].get<int>());
}

// The image and video plugin (src/io/media.hpp) is loaded only to read what libjpeg alone
// cannot (src/io/image_io.cpp: a plain JPEG needs no OpenCV): a copy of the program without it
// runs the built-in scene and plain JPEGs, and names the plugin, in one line, for a PNG.
TEST(BadInput, AMissingMediaPluginIsOneLineAndTheSceneNeedsNone) {
    ASSERT_EQ(0, std::system("rm -rf lonely && mkdir lonely && cp " BINOFEAT_BINARY_DIR
                             "/binofeat-sim lonely/"));
    EXPECT_EQ(0, binofeat::test::run_program(
                     "lonely/binofeat-sim", "--quiet --out lonely/scene " + kSmall + "--frames 2"));
    EXPECT_EQ(0, binofeat::test::run_program("lonely/binofeat-sim",
                                             "--quiet --out lonely/jpeg --left " + kData +
                                                 "/left01.jpg --right " + kData + "/right01.jpg"));
    std::string err;
    const int rc = binofeat::test::run_program(
        "lonely/binofeat-sim", "--quiet --out lonely/files --image " + kData + "/basketball1.png",
        &err);
    EXPECT_EQ(2, rc);
    EXPECT_EQ(0u, err.find("binofeat-sim: error: ")) << err;
    EXPECT_NE(std::string::npos, err.find("libbinofeat_media.so")) << err;
    EXPECT_EQ(std::string::npos, err.find("(more lines)")) << err;
    EXPECT_FALSE(binofeat::test::exists("lonely/files"));
}

// The interruption cases run as they are and with OpenBLAS's pthread build preloaded: its
// threads exist before main and take process-directed signals unless the program's mechanism
// reaches them (tools/stop_signals.hpp, docs/signals.md).
class Interruption : public testing::TestWithParam<bool> {
  protected:
    void SetUp() override {
        g_preload.clear();
        if (!GetParam()) return;
        g_preload = openblas_pthread();
        ASSERT_FALSE(g_preload.empty())
            << "OpenBLAS's pthread library is missing: run scripts/setup.sh "
               "(libopenblas0-pthread)";
    }
    void TearDown() override { g_preload.clear(); }

    // The library is in the process, and with it threads that were not the program's.
    void expect_preloaded(pid_t pid) {
        if (g_preload.empty()) return;
        EXPECT_NE(std::string::npos,
                  slurp("/proc/" + std::to_string(pid) + "/maps").find("libopenblas"));
    }
};

INSTANTIATE_TEST_SUITE_P(Libraries, Interruption, testing::Values(false, true),
                         [](const testing::TestParamInfo<bool>& info) {
                             return info.param ? std::string("WithOpenBlasThreads")
                                               : std::string("AsBuilt");
                         });

TEST_P(Interruption, SigintStopsAtAFrameBoundaryWithAWholeSetMarkedInterrupted) {
    std::system("rm -rf int_out");
    const pid_t pid = start("--quiet " + kSmall + "--frames 20000 --out int_out", "int.log");
    std::this_thread::sleep_for(std::chrono::seconds(3));
    expect_preloaded(pid);
    kill(pid, SIGINT);
    EXPECT_EQ(130, wait_exit(pid));
    const std::string log = slurp("int.log");
    EXPECT_NE(std::string::npos, log.find("binofeat-sim: interrupted by SIGINT after ")) << log;
    ASSERT_TRUE(exists("int_out/stats.json"));
    const json js = json::parse(slurp("int_out/stats.json"));
    EXPECT_EQ("interrupted", js["status"]);
    const int done = js["frames_processed"].get<int>();
    EXPECT_GT(done, 0);
    EXPECT_LT(done, 20000);
    expect_whole_set("int_out", "interrupted");
    // Every frame done has its matches; what the CSV names beyond them were in flight.
    const std::set<int> matched = csv_frames("int_out/matches.csv");
    for (int k = 0; k < done; ++k) EXPECT_TRUE(matched.count(k)) << "frame " << k;
    EXPECT_LE(*matched.rbegin(), done - 1 + js["frames_in_flight"].get<int>());
    EXPECT_TRUE(staging_left("int_out").empty());
}

TEST_P(Interruption, SigtermIsExit143AndASecondSignalLeavesTheFolderAsItWas) {
    std::system("rm -rf term_out");
    // With a trace window the run never reaches: the set is still written, the trace marked.
    pid_t pid = start(
        "--quiet " + kSmall + "--frames 20000 --vcd --vcd-frames 15000 --out term_out", "term.log");
    std::this_thread::sleep_for(std::chrono::seconds(2));
    expect_preloaded(pid);
    kill(pid, SIGTERM);
    EXPECT_EQ(143, wait_exit(pid));
    const json term = json::parse(slurp("term_out/stats.json"));
    EXPECT_EQ("interrupted", term["status"]);
    EXPECT_TRUE(term["trace"]["start_cycle"].is_null());
    // SIGHUP (the terminal went away) too.
    pid = start("--quiet " + kSmall + "--frames 20000 --out term_out", "term.log");
    std::this_thread::sleep_for(std::chrono::seconds(2));
    kill(pid, SIGHUP);
    EXPECT_EQ(129, wait_exit(pid));
    EXPECT_EQ("interrupted", json::parse(slurp("term_out/stats.json"))["status"]);
    EXPECT_TRUE(staging_left("term_out").empty());

    // The cycle-level twin at 1024x768 takes about half a second a frame: the second signal comes
    // once the first has been taken (two sent at once would be delivered as one) and, nearly
    // always, before the frame in progress ends. Where that frame ended first (the run then
    // wrote its set before the second signal), the set must be whole, and the case is tried
    // again: one of three tries must leave the folder as it was.
    bool unchanged = false;
    for (int attempt = 0; attempt < 3 && !unchanged; ++attempt) {
        earlier_run("twice_out");
        const auto before = folder("twice_out");
        pid = start("--quiet --config " + kSource +
                        "/configs/paper.cfg --set soc.check_mode=true --set soc.width=1024 "
                        "--set soc.height=768 --frames 20000 --out twice_out",
                    "twice.log");
        std::this_thread::sleep_for(std::chrono::seconds(2));
        kill(pid, SIGINT);
        for (int i = 0; i < 200 && slurp("twice.log").find("stopping after") == std::string::npos;
             ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        kill(pid, SIGINT);
        EXPECT_EQ(130, wait_exit(pid));
        EXPECT_TRUE(staging_left("twice_out").empty());
        unchanged = slurp("twice.log").find("the output folder is unchanged") != std::string::npos;
        if (unchanged) {
            EXPECT_TRUE(folder("twice_out") == before);
        } else {
            expect_whole_set("twice_out", "the frame ended before the second signal");
        }
    }
    EXPECT_TRUE(unchanged) << "no try's second signal came before its frame ended";
}

// A signal at any moment of a short run (starting, simulating, writing, replacing the folder)
// leaves either the earlier set or a whole new one: never a mix, never a staging folder.
TEST_P(Interruption, ASignalAtAnyMomentLeavesTheOldSetOrAWholeNewOne) {
    std::mt19937 rng(7);
    int old_sets = 0, new_sets = 0, before_main = 0;
    for (int i = 0; i < 24; ++i) {
        earlier_run("any_out");
        const auto before = folder("any_out");
        // The run takes about 0.4 s here: the signal falls anywhere in it, or just after.
        const pid_t pid =
            start("--quiet --config " + kSource + "/configs/paper.cfg --frames 3 --out any_out",
                  "any.log");
        std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 600));
        kill(pid, i % 2 ? SIGTERM : SIGINT);
        if (i % 4 == 3) kill(pid, SIGINT);  // sometimes a second one at once
        const int rc = wait_exit(pid);
        const auto now = folder("any_out");
        // A signal that comes while the program is still being loaded, before main installs its
        // handler, takes its default action: the process dies with nothing started.
        if (rc == -SIGINT || rc == -SIGTERM) {
            ++before_main;
            EXPECT_EQ("", slurp("any.log")) << "run " << i << " died after it had started";
            EXPECT_TRUE(now == before) << "run " << i;
        } else {
            EXPECT_TRUE(rc == 0 || rc == 130 || rc == 143) << rc;
        }
        ASSERT_TRUE(now.count("notes.txt")) << "the user's file stays";
        if (now == before) {
            ++old_sets;
        } else {
            ++new_sets;
            for (const char* f :
                 {"stats.json", "config.cfg", "features.csv", "matches.csv", "ethernet.pcap"}) {
                EXPECT_TRUE(!before.count(f) || before.at(f) != now.at(f))
                    << "run " << i << ": " << f << " is the earlier run's beside a new set";
            }
            EXPECT_FALSE(now.count("trace.vcd")) << "an earlier run's trace beside a new set";
            expect_whole_set("any_out", "run " + std::to_string(i));
        }
        EXPECT_TRUE(staging_left("any_out").empty());
    }
    std::printf("signals left %d old sets (%d before main) and %d whole new ones\n", old_sets,
                before_main, new_sets);
}

// The trace is written as the run goes: no block records a change after its time has been
// written, in the regimes where blocks record late (intervals at the end of their work, a slow
// matcher, a narrow port, the cycle-level twin, two extractors).
TEST(Trace, NoChangeArrivesAfterItsTimeWasWritten) {
    const std::string paper = "--config " + kSource + "/configs/paper.cfg --frames 6 ";
    const std::vector<std::string> regimes = {
        paper + "--vcd",
        paper + "--set me.cores=1 --vcd --vcd-frames 2:3",
        paper + "--set ddr.beat_bytes=1 --vcd --vcd-frames 1:4 --vcd-blocks ddr,rectifier",
        kSmall + "--frames 6 --set soc.check_mode=true --vcd",
        paper + "--set fe.count=2 --set camera.pclk_mhz=150 --vcd --vcd-frames 2",
        paper + "--set rect.calib=" + kSource + "/configs/opencv_stereo_calib.yml --vcd " +
            "--vcd-start 1000000 --vcd-end 2000000",
    };
    // A window late in the run costs what one early in it does: the changes before it are
    // folded into the initial values as the frames before it pass.
    std::size_t early = 0, late = 0;
    for (const char* w : {"2", "14"}) {
        std::system("rm -rf trace_out");
        ASSERT_EQ(0, binofeat::test::run_program(kSim, "--quiet --out trace_out " + paper +
                                                           "--frames 16 --vcd --vcd-frames " + w));
        const json js = json::parse(slurp("trace_out/stats.json"));
        (std::string(w) == "2" ? early : late) =
            js["trace"]["peak_buffered_changes"].get<std::size_t>();
    }
    EXPECT_LT(static_cast<double>(late), 1.5 * static_cast<double>(early))
        << "frame 2: " << early << " changes held at most, frame 14: " << late;
    for (const std::string& r : regimes) {
        std::system("rm -rf trace_out");
        ASSERT_EQ(0, binofeat::test::run_program(kSim, "--quiet --out trace_out " + r)) << r;
        const json js = json::parse(slurp("trace_out/stats.json"));
        EXPECT_EQ(0, js["trace"]["late_changes"].get<int>()) << r;
        EXPECT_GT(js["trace"]["changes"].get<int>(), 100) << r;
        // Time stamps rise and stay in the window.
        std::ifstream vcd("trace_out/trace.vcd");
        long long last = -1;
        bool rising = true;
        const double ps = 1e6 / 100;  // 100 MHz
        const double lo = js["trace"]["start_cycle"].get<double>() * ps,
                     hi = js["trace"]["end_cycle"].is_null()
                              ? 1e300
                              : js["trace"]["end_cycle"].get<double>() * ps;
        for (std::string l; std::getline(vcd, l);) {
            if (l.empty() || l[0] != '#') continue;
            const long long t = std::stoll(l.substr(1));
            rising = rising && t > last && t >= lo - ps && t <= hi + ps;
            last = t;
        }
        EXPECT_TRUE(rising) << r;
    }
}

// Worker threads change nothing: --threads 1 and --threads 3 write the same features, matches
// and packets in every regime (trigger and free-running cameras, a real calibration, two
// extractors, monocular, image files, the cycle-level twin), and with more than one thread the
// extractor takes the workers' key points for the rows that arrived as expected.
TEST(Threads, OutputsAreTheSameWithAnyNumberOfThreads) {
    const std::string paper = "--config " + kSource + "/configs/paper.cfg ";
    const std::vector<std::string> regimes = {
        paper + "--frames 5",
        "--config " + kSource + "/configs/dvp60.cfg --frames 5",
        paper + "--frames 4 --set fe.count=2 --set camera.pclk_mhz=150",
        "--config " + kSource + "/configs/paper_mono.cfg --frames 5",
        paper + "--left " + kData + "/left0[1-4].jpg --right " + kData + "/right0[1-4].jpg",
        kSmall + "--frames 4 --set soc.check_mode=true",
    };
    for (const std::string& r : regimes) {
        for (const char* t : {"1", "3"}) {
            std::system(("rm -rf threads_" + std::string(t)).c_str());
            ASSERT_EQ(0,
                      binofeat::test::run_program(kSim, "--quiet --out threads_" + std::string(t) +
                                                            " --threads " + t + " " + r))
                << r;
        }
        for (const char* f : {"features.csv", "matches.csv", "ethernet.pcap"})
            EXPECT_TRUE(slurp(std::string("threads_1/") + f) ==
                        slurp(std::string("threads_3/") + f))
                << r << ": " << f;
        const json one = json::parse(slurp("threads_1/stats.json")),
                   three = json::parse(slurp("threads_3/stats.json"));
        EXPECT_EQ(one["fps"], three["fps"]) << r;
        EXPECT_EQ(one["frames"], three["frames"]) << r;
        EXPECT_EQ(0.0, one["simulator"]["extractor_rows_from_workers"].get<double>()) << r;
        if (r.find("check_mode") == std::string::npos) {
            EXPECT_GT(three["simulator"]["extractor_rows_from_workers"].get<double>(), 0.9) << r;
        }
        // Who used the CPU: the simulation thread always, workers only where there are some,
        // and no thread more than the loop's wall time allowed it.
        for (const json* s : {&one, &three}) {
            const json& sim = (*s)["simulator"];
            EXPECT_GT(sim["simulation_thread_cpu_seconds"].get<double>(), 0.0) << r;
            EXPECT_LE(sim["simulation_thread_cpu_seconds"].get<double>(),
                      sim["wall_seconds"].get<double>() + 0.01)
                << r;
        }
        EXPECT_EQ(0.0, one["simulator"]["worker_cpu_seconds"].get<double>()) << r;
        EXPECT_GT(three["simulator"]["worker_cpu_seconds"].get<double>(), 0.0) << r;
    }
}
