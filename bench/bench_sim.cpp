// Simulator speed: simulated binocular frames per wall-clock second for the paper preset (VCD
// off), beside the reference tool alone on the same frames, in the same run. Each program runs
// as a whole process (a SystemC kernel cannot be elaborated twice), `repetitions` times; the
// medians and their ratio are printed. Input: opencv-doc's 14 stereo pairs (docs/benchmarks.md).
// Then the built-in scene with one thread, with the machine's cores (--threads) and in the check
// mode, and, given a second build folder, that build's default on the same frames: interleaved,
// against the silicon's 162.76 frames per second and against that baseline.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

double seconds(const std::string& cmd) {
    const auto t0 = std::chrono::steady_clock::now();
    if (std::system(cmd.c_str()) != 0) {
        std::fprintf(stderr, "bench_sim: failed: %s\n", cmd.c_str());
        std::exit(1);
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string bin = argc > 1 ? argv[1] : ".";
    const std::string src = argc > 2 ? argv[2] : "..";
    const int frames = argc > 3 ? std::atoi(argv[3]) : 50;
    const int reps = argc > 4 ? std::atoi(argv[4]) : 5;
    const std::string baseline = argc > 5 ? argv[5] : "";
    const std::string data = "/usr/share/doc/opencv-doc/examples/data";
    const int pairs[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14};
    // The pairs repeated until there are `frames` of them (each input is processed once).
    const int n = static_cast<int>(sizeof pairs / sizeof pairs[0]);
    std::string left, right;
    for (int i = 0; i < frames; ++i) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%02d.jpg", pairs[i % n]);
        left += " " + data + "/left" + buf;
        right += " " + data + "/right" + buf;
    }
    const std::string sim = bin + "/binofeat-sim --quiet --config " + src +
                            "/configs/paper.cfg --frames " + std::to_string(frames) + " --left" +
                            left + " --right" + right + " --out bench_sim_out >/dev/null 2>&1";
    std::vector<double> t_sim;
    for (int i = 0; i < reps; ++i) t_sim.push_back(seconds(sim));
    // The frames the model processed, in order (all of them unless a camera free-runs).
    std::ifstream in("bench_sim_out/stats.json");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string js = ss.str();
    const std::regex re("\"camera_frame\": (\\d+)");
    std::string rl, rr;
    int processed = 0;
    for (std::sregex_iterator it(js.begin(), js.end(), re), end; it != end && processed < frames;
         ++it) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%02d.jpg", pairs[std::stoi((*it)[1]) % n]);
        rl += " " + data + "/left" + buf;
        rr += " " + data + "/right" + buf;
        ++processed;
    }
    const std::string ref = bin + "/binofeat-ref --left" + rl + " --right" + rr +
                            " --out bench_ref_out >/dev/null 2>&1";
    std::vector<double> t_ref;
    for (int i = 0; i < reps; ++i) t_ref.push_back(seconds(ref));
    const double ms = median(t_sim), mr = median(t_ref);
    std::printf("frames processed          %d\n", processed);
    std::printf("binofeat-sim (median)     %.3f s  %.1f frames/s\n", ms, processed / ms);
    std::printf("binofeat-ref (median)     %.3f s  %.1f frames/s\n", mr, processed / mr);
    std::printf("sim / ref                 %.2f\n", ms / mr);

    // The built-in scene: --threads 1, the default (the cores), the check mode and the baseline
    // build's default, in turns.
    const std::string args = " --quiet --config " + src + "/configs/paper.cfg --frames " +
                             std::to_string(frames) + " --out bench_sim_scene";
    const std::string scene = bin + "/binofeat-sim" + args;
    std::vector<double> t1, tn, tc, tb;
    for (int i = 0; i < reps; ++i) {
        t1.push_back(seconds(scene + " --threads 1 >/dev/null 2>&1"));
        tn.push_back(seconds(scene + " >/dev/null 2>&1"));
        tc.push_back(seconds(scene + " --set soc.check_mode=true >/dev/null 2>&1"));
        if (!baseline.empty())
            tb.push_back(seconds(baseline + "/binofeat-sim" + args + " >/dev/null 2>&1"));
    }
    const double silicon = 162.76;
    const auto line = [&](const char* what, double t) {
        std::printf("%-26s%.3f s  %.1f frames/s  (%.2f x the silicon)\n", what, t, frames / t,
                    frames / t / silicon);
    };
    const double m1 = median(t1), mn = median(tn);
    line("scene, --threads 1", m1);
    line("scene, --threads default", mn);
    line("scene, check mode", median(tc));
    std::printf("threads speed-up          %.2f\n", m1 / mn);
    if (!baseline.empty()) {
        const double mb = median(tb);
        line("scene, baseline build", mb);
        std::printf("speed-up on the baseline  %.2f\n", mb / mn);
    }
    return 0;
}
