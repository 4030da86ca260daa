// binofeat-eval: accuracy of our extractor and matcher (fixed and float datapaths) beside OpenCV's
// ORB, SIFT, AKAZE and BRISK on homography pairs and stereo pairs with ground truth, and the
// fixed-point error analysis. Writes its CSV / JSON / PNG files into --out DIR
// (docs/evaluation.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "cli.hpp"
#include "eval_run.hpp"
#include "io/algo_params.hpp"
#include "io/io.hpp"
#include "io/params.hpp"

using namespace binofeat;

namespace {

const char* kUsage =
    "usage: binofeat-eval --out DIR [--quick] [--data DIR] [--set key=value]...\n"
    "                     [--aloe-threshold T]\n"
    "       binofeat-eval --list-params\n"
    "  --data DIR  opencv-doc's example data (graf1.png, graf3.png, H1to3p.xml, aloeL.jpg,\n"
    "              aloeR.jpg, aloeGT.png); default " BINOFEAT_DATA
    "\n"
    "  --quick     ORB as the only OpenCV peer, two error-analysis variants (for tests)\n"
    "  --set       an algo.* parameter of binofeat-ref (both datapaths use it)\n"
    "  --aloe-threshold T  our detector threshold on the halved aloe pair (default 45)\n"
    "  --list-params       every algo.* parameter with its default, range and meaning\n"
    "  --help, -h          this text\n"
    "Exit status: 0 done, 2 bad input or configuration.\n";

}  // namespace

int main(int argc, char** argv) {
    const char* prog = "binofeat-eval";
    try {
        const auto start = std::chrono::steady_clock::now();
        eval::EvalOptions opt;
        ParamTable table;
        std::string datapath, out_dir, data_dir = BINOFEAT_DATA;
        double aloe_threshold = eval::kAloeDetectorThreshold;
        register_params(table, opt.algo, datapath);
        cli::Args args(argc, argv);
        if (args.done()) {
            std::fputs(kUsage, stderr);
            return 2;
        }
        while (!args.done()) {
            const std::string o = args.next_option();
            if (o == "--out") {
                out_dir = args.value(o);
            } else if (o == "--data") {
                data_dir = args.value(o);
            } else if (o == "--aloe-threshold") {
                const std::string v = args.value(o);
                char* end = nullptr;
                aloe_threshold = std::strtod(v.c_str(), &end);
                if (end == v.c_str() || *end != '\0' || !(aloe_threshold > 0)) {
                    throw ParamError("--aloe-threshold needs a positive number, not '" + v + "'");
                }
            } else if (o == "--quick") {
                opt.quick = true;
            } else if (o == "--set") {
                table.set_assignment(args.value(o));
            } else if (o == "--list-params") {
                std::cout << table.describe();
                return 0;
            } else if (o == "--help" || o == "-h") {
                std::cout << kUsage;
                return 0;
            } else {
                throw ParamError("unknown option '" + o + "'");
            }
        }
        if (out_dir.empty()) throw ParamError("--out DIR is required");

        // Every input before any output.
        const auto pairs = eval::homography_pairs(data_dir);
        const std::vector<eval::StereoPair> stereo = {eval::aloe_pair(data_dir, aloe_threshold),
                                                      eval::scene_pair()};
        OutputDir out(out_dir);
        out.check_writable();

        const auto results = eval::evaluate(pairs, stereo, opt);
        const double runtime =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const auto files = eval::report(pairs, stereo, results, opt, table.to_json(2), runtime);
        for (const auto& [name, content] : files) out.write(name, content);
        std::printf("binofeat-eval: %zu files in %s, %.1f s\n", files.size(), out_dir.c_str(),
                    runtime);
        return 0;
    } catch (const std::exception& e) {
        // OpenCV's messages span lines; the error is one.
        std::string msg = e.what();
        for (char& c : msg) c = c == '\n' ? ' ' : c;
        while (!msg.empty() && msg.back() == ' ') msg.pop_back();
        return cli::fail(prog, msg);
    }
}
