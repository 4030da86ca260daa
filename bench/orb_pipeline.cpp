// The baseline of the reference tool's speed (docs/benchmarks.md): the same job done with OpenCV
// as a user would write it (OpenCV's feature-matching tutorial). For each stereo pair: read both
// images as grey, ORB (1000 features) on each, brute-force Hamming matching of each left key
// point to its two nearest with Lowe's ratio test (0.8; binofeat's matcher has a ratio test
// too) left -> right (stereo) and, from the second pair on, left -> previous left (trace); then
// features.csv and matches.csv. One process, start-up and files included, as binofeat-ref is
// measured.
//
// usage: orb_pipeline --left L... --right R... --out DIR
#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

namespace {

int fail(const std::string& what) {
    std::fprintf(stderr, "orb_pipeline: %s\n", what.c_str());
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> lefts, rights;
    std::string out;
    std::vector<std::string>* list = nullptr;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--left") {
            list = &lefts;
        } else if (a == "--right") {
            list = &rights;
        } else if (a == "--out" && i + 1 < argc) {
            out = argv[++i];
            list = nullptr;
        } else if (list != nullptr && a.rfind("--", 0) != 0) {
            list->push_back(a);
        } else {
            return fail("usage: orb_pipeline --left L... --right R... --out DIR");
        }
    }
    if (lefts.empty() || lefts.size() != rights.size() || out.empty())
        return fail("give as many --left as --right images, and --out DIR");
    mkdir(out.c_str(), 0777);

    auto orb = cv::ORB::create(1000);
    cv::BFMatcher matcher(cv::NORM_HAMMING);
    std::ofstream features(out + "/features.csv"), matches(out + "/matches.csv");
    features << "frame,camera,x,y,response\n";
    matches << "frame,kind,x0,y0,x1,y1,distance\n";
    std::vector<cv::KeyPoint> previous_points;
    cv::Mat previous;
    for (std::size_t i = 0; i < lefts.size(); ++i) {
        const cv::Mat left = cv::imread(lefts[i], cv::IMREAD_GRAYSCALE);
        const cv::Mat right = cv::imread(rights[i], cv::IMREAD_GRAYSCALE);
        if (left.empty() || right.empty()) return fail("cannot read pair " + std::to_string(i));
        std::vector<cv::KeyPoint> kl, kr;
        cv::Mat dl, dr;
        orb->detectAndCompute(left, cv::noArray(), kl, dl);
        orb->detectAndCompute(right, cv::noArray(), kr, dr);
        for (const auto* side : {&kl, &kr})
            for (const cv::KeyPoint& k : *side)
                features << i << ',' << (side == &kl ? 'L' : 'R') << ',' << k.pt.x << ',' << k.pt.y
                         << ',' << k.response << '\n';
        const auto match = [&](const char* kind, const cv::Mat& other_descriptors,
                               const std::vector<cv::KeyPoint>& other) {
            if (dl.empty() || other_descriptors.empty()) return;
            std::vector<std::vector<cv::DMatch>> nearest;
            matcher.knnMatch(dl, other_descriptors, nearest, 2);
            for (const auto& pair : nearest) {
                if (pair.empty() ||
                    (pair.size() == 2 && pair[0].distance >= 0.8f * pair[1].distance))
                    continue;
                const cv::DMatch& m = pair[0];
                matches << i << ',' << kind << ',' << kl[m.queryIdx].pt.x << ','
                        << kl[m.queryIdx].pt.y << ',' << other[m.trainIdx].pt.x << ','
                        << other[m.trainIdx].pt.y << ',' << m.distance << '\n';
            }
        };
        match("stereo", dr, kr);
        if (!previous.empty()) match("trace", previous, previous_points);
        previous = dl;
        previous_points = kl;
    }
    return features && matches ? 0 : fail("cannot write into " + out);
}
