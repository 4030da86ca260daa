// binofeat-ref: the reference algorithm on files. Writes features.csv, matches.csv and
// summary.json into --out DIR (formats in docs/formats.md).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "algorithm/extractor.hpp"
#include "cli.hpp"
#include "io/algo_params.hpp"
#include "io/calibration.hpp"
#include "io/io.hpp"
#include "io/params.hpp"
#include "io/reference.hpp"

using namespace binofeat;

namespace {

const char* kUsage =
    "usage: binofeat-ref (--left L... --right R... | --image I...) --out DIR\n"
    "                    [--datapath fixed|float] [--set key=value]... [--calib FILE]\n"
    "                    [--dump-stages]\n"
    "       binofeat-ref [--set key=value]... --list-params\n"
    "       binofeat-ref --write-pattern FILE\n"
    "       binofeat-ref --help\n"
    "The reference algorithm alone on image files: writes DIR/features.csv, matches.csv and\n"
    "summary.json (docs/formats.md).\n"
    "Options:\n"
    "  --left L... --right R...  stereo image files (lists or globs), one pair per frame\n"
    "  --image I...         monocular image files\n"
    "  --out DIR            the output folder (required with an input)\n"
    "  --set key=value      one algo.* parameter (--list-params); applied in the order given\n"
    "  --datapath fixed|float  the same as --set algo.datapath=...\n"
    "  --calib FILE         rectify first with this stereo calibration (OpenCV YAML/XML)\n"
    "  --dump-stages        also write each frame's rectified images as PGM files\n"
    "  --list-params        every parameter with its value, unit, meaning and range; exit 0\n"
    "  --write-pattern FILE the BRIEF pattern as CSV; exit 0\n"
    "  --help, -h           this text; exit 0\n"
    "Exit status: 0 done, 2 bad input or configuration (nothing written; also without any\n"
    "option).\n";

std::string pattern_csv() {
    std::ostringstream os;
    os << "pair,x1,y1,x2,y2\n";
    const auto& p = default_brief_pattern();
    for (int i = 0; i < kBriefPairs; ++i) {
        os << i << ',' << p[i].x1 << ',' << p[i].y1 << ',' << p[i].x2 << ',' << p[i].y2 << '\n';
    }
    return os.str();
}

std::string summary_json(const ParamTable& table, const std::vector<FrameResult>& frames,
                         bool binocular) {
    std::ostringstream os;
    os << "{\n  \"mode\": \"" << (binocular ? "binocular" : "monocular") << "\",\n";
    os << "  \"brief_seed\": " << kBriefSeed << ",\n";
    os << "  \"parameters\": " << table.to_json(2) << ",\n  \"frames\": [";
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const auto& f = frames[i];
        os << (i ? "," : "") << "\n    {\"frame\": " << f.frame
           << ", \"features_left\": " << f.left.features.size()
           << ", \"features_right\": " << f.right.features.size()
           << ", \"dropped_left\": " << f.left.dropped << ", \"dropped_right\": " << f.right.dropped
           << ", \"stereo_matches\": " << f.stereo.size()
           << ", \"trace_matches\": " << f.trace.size() << "}";
    }
    os << "\n  ]\n}\n";
    return os.str();
}

void write_pgm(const OutputDir& out, const std::string& name, const ImageU8& img) {
    std::string s =
        "P5\n" + std::to_string(img.width) + " " + std::to_string(img.height) + "\n255\n";
    s.append(reinterpret_cast<const char*>(img.data.data()), img.data.size());
    out.write(name, s);
}

}  // namespace

int main(int argc, char** argv) {
    const char* prog = "binofeat-ref";
    try {
        AlgoParams params;
        ParamTable table;
        std::string datapath;
        register_params(table, params, datapath);
        std::vector<std::string> lefts, rights, images;
        std::string out_dir, calib;
        bool dump = false, list_params = false;
        cli::Args args(argc, argv);
        if (args.done()) {
            std::fputs(kUsage, stderr);
            return 2;
        }
        while (!args.done()) {
            const std::string opt = args.next_option();
            if (opt == "--left") {
                lefts = expand_globs(args.values(opt));
            } else if (opt == "--right") {
                rights = expand_globs(args.values(opt));
            } else if (opt == "--image") {
                images = expand_globs(args.values(opt));
            } else if (opt == "--out") {
                out_dir = args.value(opt);
            } else if (opt == "--datapath") {
                table.set("algo.datapath", args.value(opt));
            } else if (opt == "--set") {
                table.set_assignment(args.value(opt));
            } else if (opt == "--calib") {
                calib = args.value(opt);
            } else if (opt == "--dump-stages") {
                dump = true;
            } else if (opt == "--list-params") {
                list_params = true;
            } else if (opt == "--write-pattern") {
                const std::string path = args.value(opt);
                const auto slash = path.rfind('/');
                OutputDir dir(slash == std::string::npos ? "." : path.substr(0, slash));
                dir.write(slash == std::string::npos ? path : path.substr(slash + 1),
                          pattern_csv());
                return 0;
            } else if (opt == "--help" || opt == "-h") {
                std::cout << kUsage;
                return 0;
            } else {
                throw ParamError("unknown option '" + opt + "' (see --help)");
            }
        }
        if (list_params) {  // the values after every --set, wherever --list-params stands
            std::cout << table.describe();
            return 0;
        }
        params.extractor.datapath = datapath == "float" ? Datapath::Float : Datapath::Fixed;
        const bool binocular = images.empty();
        if (binocular && (lefts.empty() || rights.empty())) {
            throw ParamError("give --left and --right, or --image");
        }
        if (!images.empty() && (!lefts.empty() || !rights.empty())) {
            throw ParamError("--image (monocular) cannot be combined with --left/--right");
        }
        if (binocular && lefts.size() != rights.size()) {
            throw ParamError(std::to_string(lefts.size()) + " left images but " +
                             std::to_string(rights.size()) + " right images");
        }
        if (out_dir.empty()) throw ParamError("--out DIR is required");
        const std::vector<std::string>& firsts = binocular ? lefts : images;

        // Read everything before writing anything.
        std::vector<ImageU8> left_imgs, right_imgs;
        for (const auto& f : firsts) left_imgs.push_back(load_grey(f));
        for (const auto& f : rights) right_imgs.push_back(load_grey(f));
        const int w = left_imgs[0].width, h = left_imgs[0].height;
        for (std::size_t i = 0; i < left_imgs.size(); ++i) {
            auto same = [&](const ImageU8& img, const std::string& name) {
                if (img.width != w || img.height != h) {
                    throw InputError("image '" + name + "' is " + std::to_string(img.width) + "x" +
                                     std::to_string(img.height) + ", but '" + firsts[0] + "' is " +
                                     std::to_string(w) + "x" + std::to_string(h));
                }
            };
            same(left_imgs[i], firsts[i]);
            if (binocular) same(right_imgs[i], rights[i]);
        }
        validate(params, w, h);
        std::optional<RectifyMap> lmap, rmap;
        if (!calib.empty()) {
            StereoMaps maps = load_stereo_maps(calib, w, h);
            lmap = std::move(maps.left);
            rmap = std::move(maps.right);
        }
        OutputDir out(out_dir);
        out.check_writable();

        ReferenceChain chain(w, h, params, binocular, lmap, rmap);
        std::vector<FrameResult> results;
        std::vector<ImageFeatures> feats;
        std::vector<Match> matches;
        for (std::size_t i = 0; i < left_imgs.size(); ++i) {
            FrameResult r = chain.process(left_imgs[i], binocular ? &right_imgs[i] : nullptr, dump);
            feats.push_back(r.left);
            if (binocular) feats.push_back(r.right);
            matches.insert(matches.end(), r.stereo.begin(), r.stereo.end());
            matches.insert(matches.end(), r.trace.begin(), r.trace.end());
            if (dump) {
                write_pgm(out, "rectified_" + std::to_string(i) + "_L.pgm", r.rect_left);
                if (binocular)
                    write_pgm(out, "rectified_" + std::to_string(i) + "_R.pgm", r.rect_right);
                r.rect_left = {};
                r.rect_right = {};
            }
            results.push_back(std::move(r));
        }
        out.write("features.csv", features_csv(feats));
        out.write("matches.csv", matches_csv(matches));
        out.write("summary.json", summary_json(table, results, binocular));
        std::size_t nf = 0;
        for (const auto& f : feats) nf += f.features.size();
        std::printf("%zu frames, %zu features, %zu matches -> %s\n", results.size(), nf,
                    matches.size(), out_dir.c_str());
        return 0;
    } catch (const std::exception& e) {
        return cli::fail(prog, e.what());
    }
}
