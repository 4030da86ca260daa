// Writes the fuzz targets' seed corpora (tests/fuzz/corpus/<target>/): small valid inputs of
// every kind each target reads, made with the project's own writers. Run from the source tree:
//   cmake --build build --target make_fuzz_corpus && build/make_fuzz_corpus tests/fuzz/corpus
// The files are checked in; this program says how they were made (and remakes them).

#include <png.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "io/calibration.hpp"
#include "io/results.hpp"

namespace {

using namespace binofeat;

void copy_file(const std::string& from, const std::string& to) {
    std::ifstream in(from, std::ios::binary);
    std::ofstream(to, std::ios::binary) << in.rdbuf();
}

cv::Mat pattern(int w, int h, int type) {
    cv::Mat m(h, w, type);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < m.channels(); ++c)
                m.ptr<std::uint8_t>(y)[x * m.channels() + c] =
                    static_cast<std::uint8_t>((x * 29 + y * 13 + c * 71) ^ (x * y));
    return m;
}

// PNGs OpenCV does not write: palette with transparency, grey + alpha, interlaced.
void write_png(const std::string& path, int colour_type, int interlace) {
    FILE* f = std::fopen(path.c_str(), "wb");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    const int w = 12, h = 9;
    png_set_IHDR(png, info, w, h, 8, colour_type, interlace, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_color palette[4] = {{0, 0, 0}, {255, 0, 0}, {0, 200, 0}, {30, 60, 250}};
    png_byte alpha[4] = {255, 128, 64, 0};
    if (colour_type == PNG_COLOR_TYPE_PALETTE) {
        png_set_PLTE(png, info, palette, 4);
        png_set_tRNS(png, info, alpha, 4, nullptr);
    }
    png_write_info(png, info);
    const int channels = colour_type == PNG_COLOR_TYPE_GA ? 2 : 1;
    std::vector<png_byte> pixels(static_cast<std::size_t>(w * h * channels));
    for (std::size_t i = 0; i < pixels.size(); ++i)
        pixels[i] = static_cast<png_byte>(channels == 1 ? i % 4 : i * 20 + i / 7);
    std::vector<png_bytep> rows;
    for (int y = 0; y < h; ++y) rows.push_back(pixels.data() + y * w * channels);
    png_write_image(png, rows.data());  // every pass of an interlaced image
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
}

void images(const std::string& dir) {
    const cv::Mat colour = pattern(16, 12, CV_8UC3), grey = pattern(16, 12, CV_8UC1);
    cv::imwrite(dir + "/colour.jpg", colour);
    cv::imwrite(dir + "/grey.jpg", grey);
    cv::imwrite(dir + "/progressive.jpg", colour, {cv::IMWRITE_JPEG_PROGRESSIVE, 1});
    cv::imwrite(dir + "/colour.png", colour);
    cv::imwrite(dir + "/grey16.png", [&] {
        cv::Mat m;
        grey.convertTo(m, CV_16U, 257.0);
        return m;
    }());
    write_png(dir + "/palette.png", PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE);
    write_png(dir + "/grey_alpha_interlaced.png", PNG_COLOR_TYPE_GA, PNG_INTERLACE_ADAM7);
    cv::imwrite(dir + "/colour.bmp", colour);
    cv::imwrite(dir + "/grey.pgm", grey);
    cv::imwrite(dir + "/colour.tiff", colour);
    cv::imwrite(dir + "/colour.webp", colour);
}

// The shipped calibration as it is (640x480: the fuzz target asks for 160x120, so it stops at
// the size check), and scaled to 160x120 in YAML, XML and JSON, which rectify.
void calibrations(const std::string& source, const std::string& dir) {
    const std::string shipped = source + "/configs/opencv_stereo_calib.yml";
    copy_file(shipped, dir + "/shipped_640x480.yml");
    cv::FileStorage fs(shipped, cv::FileStorage::READ);
    cv::Mat M1, D1, M2, D2, R, T;
    fs["M1"] >> M1;
    fs["D1"] >> D1;
    fs["M2"] >> M2;
    fs["D2"] >> D2;
    fs["R"] >> R;
    fs["T"] >> T;
    for (cv::Mat* M : {&M1, &M2}) M->rowRange(0, 2) /= 4.0;
    for (const char* ext : {"yml", "xml", "json"})
        save_stereo_calibration(dir + "/scaled_160x120." + ext, M1, D1, M2, D2, R, T, 160, 120);
}

// Version 2 payloads: at the narrowest and the widest coordinates, each field at its extremes.
void wide_results(const std::string& dir) {
    std::vector<PcapRecord> records;
    for (const int c : {kMinCoordinateBits, kMaxCoordinateBits}) {
        const int top = (1 << c) - 1;
        std::vector<std::uint64_t> words;
        for (int i = 0; i < 3; ++i) {
            Match m;
            m.kind = i % 2 ? MatchKind::Trace : MatchKind::Stereo;
            m.x0 = i == 1 ? 0 : top;
            m.y0 = i == 2 ? 0 : top;
            m.x1 = top - i;
            m.y1 = i;
            m.distance = i == 0 ? 255 : 17 * i;
            words.push_back(pack_result(m, c));
        }
        const auto payload = make_payload(5, 0, true, words.data(), words.size(), c);
        records.push_back({1000000u * static_cast<std::uint64_t>(c), udp_frame(payload, 4)});
        if (c == kMaxCoordinateBits)
            std::ofstream(dir + "/payload_v2.bin", std::ios::binary)
                .write(reinterpret_cast<const char*>(payload.data()),
                       static_cast<std::streamsize>(payload.size()));
    }
    std::ofstream(dir + "/wide.pcap", std::ios::binary) << pcap_file(records);
}

void results(const std::string& dir) {
    std::vector<PcapRecord> records;
    std::vector<std::uint64_t> words;
    for (int i = 0; i < 6; ++i) {
        Match m;
        m.kind = i % 2 ? MatchKind::Trace : MatchKind::Stereo;
        m.x0 = 10 + 100 * i;
        m.y0 = 20 + 50 * i;
        m.x1 = m.x0 - 3;
        m.y1 = m.y0 + (i % 2);
        m.distance = 7 * i;
        words.push_back(pack_result(m, kPaperCoordinateBits));
    }
    const auto first = make_payload(3, 0, false, words.data(), 4, kPaperCoordinateBits);
    const auto last = make_payload(3, 1, true, words.data() + 4, 2, kPaperCoordinateBits);
    records.push_back({1000000, udp_frame(first, 1)});
    records.push_back({2500000, udp_frame(last, 2)});
    records.push_back(
        {4000000, udp_frame(make_payload(4, 0, true, nullptr, 0, kPaperCoordinateBits), 3)});
    const std::string pcap = pcap_file(records);
    std::ofstream(dir + "/two_frames.pcap", std::ios::binary) << pcap;
    std::ofstream(dir + "/empty.pcap", std::ios::binary) << pcap_file({});
    std::ofstream(dir + "/payload.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(first.data()),
               static_cast<std::streamsize>(first.size()));
    const auto frame = udp_frame(last, 9);
    std::ofstream(dir + "/frame.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(frame.data()),
               static_cast<std::streamsize>(frame.size()));
    wide_results(dir);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_fuzz_corpus DIR (tests/fuzz/corpus)\n");
        return 2;
    }
    const std::string out = argv[1];
    for (const char* t : {"", "/config", "/calibration", "/image", "/pcap"})
        mkdir((out + t).c_str(), 0777);
    const std::string source = BINOFEAT_SOURCE_DIR;
    for (const char* preset : {"paper", "paper_mono", "dvp60", "small"})
        copy_file(source + "/configs/" + preset + ".cfg", out + "/config/" + preset + ".cfg");
    calibrations(source, out + "/calibration");
    images(out + "/image");
    results(out + "/pcap");
    return 0;
}
