// Tests of the strict image decoder (image_io.hpp): bit for bit what cv::imread(IMREAD_GRAYSCALE)
// gives on every opencv-doc JPEG and PNG and on PNGs of every colour type; truncated, corrupt,
// empty and oversized files are one-line InputErrors naming the file, with nothing on stderr.

#include <dirent.h>
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <vector>

#include "capture.hpp"
#include "io/io.hpp"

namespace binofeat {
namespace {

using test::stderr_of;

const std::string kData = BINOFEAT_DATA;

std::string temp(const std::string& name) {
    return testing::TempDir() + "binofeat_" + std::to_string(getpid()) + "_" + name;
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

// Expects decoding the bytes (as file `name`) to throw a one-line InputError naming the file and
// containing `what`, and nothing on stderr.
void expect_rejected(const std::vector<std::uint8_t>& bytes, const std::string& name,
                     const std::string& what) {
    const std::string path = temp(name);
    write_bytes(path, bytes);
    std::string message = "no InputError";
    const std::string err = stderr_of([&] {
        try {
            load_grey(path);
        } catch (const InputError& e) {
            message = e.what();
        }
    });
    std::remove(path.c_str());
    EXPECT_NE(message.find("'" + path + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(err, "") << name;
}

std::vector<std::string> data_images() {
    std::vector<std::string> out;
    DIR* d = opendir(kData.c_str());
    if (d == nullptr) return out;
    while (dirent* e = readdir(d)) {
        const std::string n = e->d_name;
        if (n.size() > 4 && (n.rfind(".jpg") == n.size() - 4 || n.rfind(".png") == n.size() - 4))
            out.push_back(kData + "/" + n);
    }
    closedir(d);
    std::sort(out.begin(), out.end());
    return out;
}

void expect_same_as_imread(const std::string& path) {
    const cv::Mat ref = cv::imread(path, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(ref.empty()) << path;
    std::string err;
    ImageU8 img;
    err = stderr_of([&] { img = load_grey(path); });
    EXPECT_EQ(err, "") << path;
    ASSERT_EQ(img.width, ref.cols) << path;
    ASSERT_EQ(img.height, ref.rows) << path;
    for (int y = 0; y < ref.rows; ++y)
        ASSERT_EQ(0, std::memcmp(img.row(y), ref.ptr(y), static_cast<std::size_t>(ref.cols)))
            << path << " row " << y;
}

TEST(LoadGrey, EveryOpencvDocImageAsImreadGivesIt) {
    const std::vector<std::string> images = data_images();
    ASSERT_GE(images.size(), 80u) << "opencv-doc images in " << kData;
    for (const std::string& path : images) expect_same_as_imread(path);
}

// A small colour image with detail in every channel.
cv::Mat colour_pattern(int w, int h) {
    cv::Mat m(h, w, CV_8UC3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>(x * 7 + y),
                                              static_cast<std::uint8_t>(y * 5 ^ x),
                                              static_cast<std::uint8_t>((x * y) & 255));
    return m;
}

// PNG written with libpng: palette (with transparency), grey + alpha, interlaced RGB.
void write_png(const std::string& path, int colour_type, int interlace) {
    FILE* f = std::fopen(path.c_str(), "wb");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    const int w = 37, h = 29;
    png_set_IHDR(png, info, w, h, 8, colour_type, interlace, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    std::vector<png_color> palette(16);
    std::vector<png_byte> alpha(16);
    for (int i = 0; i < 16; ++i) {
        palette[i] = {static_cast<png_byte>(i * 16), static_cast<png_byte>(255 - i * 9),
                      static_cast<png_byte>(i * i)};
        alpha[i] = static_cast<png_byte>(i * 17);
    }
    if (colour_type == PNG_COLOR_TYPE_PALETTE) {
        png_set_PLTE(png, info, palette.data(), 16);
        png_set_tRNS(png, info, alpha.data(), 16, nullptr);
    }
    png_write_info(png, info);
    const int channels = colour_type == PNG_COLOR_TYPE_RGB  ? 3
                         : colour_type == PNG_COLOR_TYPE_GA ? 2
                                                            : 1;
    std::vector<png_byte> pixels(static_cast<std::size_t>(w * h * channels));
    for (std::size_t i = 0; i < pixels.size(); ++i)
        pixels[i] = static_cast<png_byte>((i * 37 + i / 11) % (channels == 1 ? 16 : 256));
    std::vector<png_bytep> rows(h);
    for (int y = 0; y < h; ++y)
        rows[y] = pixels.data() + static_cast<std::size_t>(y * w * channels);
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
}

TEST(LoadGrey, EveryKindOfPngAsImreadGivesIt) {
    const cv::Mat bgr = colour_pattern(41, 23);
    cv::Mat bgra, grey, bgr16;
    cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    bgr.convertTo(bgr16, CV_16UC3, 257.0);
    const std::pair<std::string, cv::Mat> written[] = {
        {"bgr.png", bgr}, {"bgra.png", bgra}, {"grey.png", grey}, {"bgr16.png", bgr16}};
    for (const auto& [name, m] : written) {
        const std::string path = temp(name);
        ASSERT_TRUE(cv::imwrite(path, m)) << path;
        expect_same_as_imread(path);
        std::remove(path.c_str());
    }
    const std::pair<const char*, int> kinds[] = {{"palette.png", PNG_COLOR_TYPE_PALETTE},
                                                 {"grey_alpha.png", PNG_COLOR_TYPE_GA},
                                                 {"rgb_interlaced.png", PNG_COLOR_TYPE_RGB}};
    for (const auto& [name, type] : kinds) {
        const std::string path = temp(name);
        write_png(path, type,
                  type == PNG_COLOR_TYPE_RGB ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE);
        expect_same_as_imread(path);
        std::remove(path.c_str());
    }
    // Colour, progressive and grey JPEGs, and BMP, TIFF and PGM, which OpenCV decodes alone.
    const std::pair<std::string, std::vector<int>> jpegs[] = {
        {"colour.jpg", {}},
        {"progressive.jpg", {cv::IMWRITE_JPEG_PROGRESSIVE, 1}},
        {"colour.bmp", {}},
        {"colour.tiff", {}}};
    for (const auto& [name, params] : jpegs) {
        const std::string path = temp(name);
        ASSERT_TRUE(cv::imwrite(path, bgr, params)) << path;
        expect_same_as_imread(path);
        std::remove(path.c_str());
    }
    const std::string pgm = temp("grey.pgm");
    ASSERT_TRUE(cv::imwrite(pgm, grey));
    expect_same_as_imread(pgm);
    std::remove(pgm.c_str());
}

// A JPEG whose EXIF says "rotate 90 degrees": imread turns it, and so does load_grey.
TEST(LoadGrey, ExifOrientationAsImread) {
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", colour_pattern(60, 40), jpeg);
    const std::uint8_t tiff[] = {'M',  'M',  0, 42, 0, 0, 0, 8, 0, 1,  // one IFD entry
                                 0x01, 0x12, 0, 3,  0, 0, 0, 1, 0, 6, 0, 0, 0, 0, 0, 0};
    std::vector<std::uint8_t> app1 = {'E', 'x', 'i', 'f', 0, 0};
    app1.insert(app1.end(), std::begin(tiff), std::end(tiff));
    const std::size_t length = app1.size() + 2;
    std::vector<std::uint8_t> segment = {0xFF, 0xE1, static_cast<std::uint8_t>(length >> 8),
                                         static_cast<std::uint8_t>(length)};
    segment.insert(segment.end(), app1.begin(), app1.end());
    jpeg.insert(jpeg.begin() + 2, segment.begin(), segment.end());
    const std::string path = temp("exif.jpg");
    write_bytes(path, jpeg);
    expect_same_as_imread(path);
    EXPECT_EQ(load_grey(path).width, 40);  // turned
    std::remove(path.c_str());
}

TEST(LoadGrey, TruncatedOrCorruptJpegIsAnError) {
    const std::vector<std::uint8_t> good = read_bytes(kData + "/left01.jpg");
    ASSERT_GT(good.size(), 1000u);
    // cv::imread accepts all of these with a warning on stderr and a partial image.
    for (std::size_t keep : {good.size() / 2, good.size() * 9 / 10, good.size() - 2}) {
        const std::vector<std::uint8_t> cut(good.begin(), good.begin() + keep);
        expect_rejected(cut, "cut.jpg", "is truncated or corrupt: Premature end of JPEG file");
    }
    std::vector<std::uint8_t> marker = good;  // a marker in the middle of the entropy data
    marker[good.size() / 2] = 0xFF;
    marker[good.size() / 2 + 1] = 0xD9;
    expect_rejected(marker, "marker.jpg", "is truncated or corrupt: ");
    std::vector<std::uint8_t> header = good;  // a broken quantisation table marker
    const std::uint8_t dqt_marker[] = {0xFF, 0xDB};
    const auto dqt =
        std::search(header.begin(), header.end(), std::begin(dqt_marker), std::end(dqt_marker));
    ASSERT_NE(dqt, header.end());
    dqt[2] = 0;
    dqt[3] = 1;
    expect_rejected(header, "header.jpg", "is truncated or corrupt: ");
    expect_rejected({0xFF, 0xD8, 0xFF}, "stub.jpg", "is truncated or corrupt: ");
}

TEST(LoadGrey, TruncatedOrCorruptPngIsAnError) {
    const std::vector<std::uint8_t> good = read_bytes(kData + "/graf1.png");
    ASSERT_GT(good.size(), 1000u);
    for (std::size_t keep : {std::size_t{40}, good.size() / 2, good.size() - 12}) {
        const std::vector<std::uint8_t> cut(good.begin(), good.begin() + keep);
        expect_rejected(cut, "cut.png", "is truncated or corrupt: ");
    }
    std::vector<std::uint8_t> crc = good;  // one bit of the image data: a CRC error
    crc[good.size() / 2] ^= 0x10;
    expect_rejected(crc, "crc.png", "CRC error");
    // An ancillary chunk with a bad CRC (which libpng would only warn about) is an error too.
    std::vector<std::uint8_t> text = good;
    const std::uint8_t chunk[] = {0, 0, 0, 4, 't', 'E', 'X', 't', 'a', 0, 'b', 'c', 1, 2, 3, 4};
    text.insert(text.begin() + 33, std::begin(chunk), std::end(chunk));  // after IHDR
    expect_rejected(text, "text.png", "CRC error");
}

TEST(LoadGrey, EmptyMissingDirectoryAndUnknownFilesAreErrors) {
    expect_rejected({}, "empty.png", "is empty");
    expect_rejected({'h', 'e', 'l', 'l', 'o'}, "text.png", "cannot decode image");
    // OpenCV's BMP reader fails on this in a way OpenCV itself prints; here it is the message.
    expect_rejected({'B', 'M'}, "stub.bmp", "cannot decode image");
    try {
        load_grey("/nonexistent/x.png");
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "cannot read image '/nonexistent/x.png': No such file or directory");
    }
    try {
        load_grey(testing::TempDir());
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("a directory"), std::string::npos) << e.what();
    }
}

// Only JPEG, PNG, BMP, TIFF, PNM and WebP: other formats OpenCV has readers for (Sun raster,
// Radiance HDR, ...) are refused, and so is any file OpenCV would hand to GDCM (DICOM) or GDAL,
// whatever it starts with.
TEST(LoadGrey, OtherFormatsAreRefused) {
    std::vector<std::uint8_t> ras;
    ASSERT_TRUE(cv::imencode(".ras", colour_pattern(8, 8), ras));
    expect_rejected(ras, "sun.ras", "cannot decode image");
    expect_rejected(ras, "sun.ras", "not a JPEG, PNG, BMP, TIFF, PNM or WebP file");
    std::vector<std::uint8_t> hdr;
    ASSERT_TRUE(cv::imencode(".hdr", cv::Mat(4, 4, CV_32FC3, cv::Scalar(0.5, 1, 2)), hdr));
    expect_rejected(hdr, "light.hdr", "not a JPEG, PNG, BMP, TIFF, PNM or WebP file");
    // A BMP with "DICM" at byte 128, as a DICOM file has.
    std::vector<std::uint8_t> bmp;
    ASSERT_TRUE(cv::imencode(".bmp", colour_pattern(16, 16), bmp));
    ASSERT_GT(bmp.size(), 132u);
    std::copy_n("DICM", 4, bmp.begin() + 128);
    expect_rejected(bmp, "dicom.bmp", "a BMP file with a DICOM or DTED mark");
    // Found by fuzz_image: GDCM's reader aborted the process on this file.
    expect_rejected(read_bytes(std::string(BINOFEAT_SOURCE_DIR) +
                               "/tests/fuzz/regressions/image/crash_gdcm_assert.dcm"),
                    "gdcm.dcm", "cannot decode image");
}

// Decodes from several threads at once, among them ones whose OpenCV decoder writes to std::cerr
// (taken over while it runs): every answer is the one a lone decode gives.
TEST(LoadGrey, ThreadsDecodeAtOnce) {
    std::vector<std::uint8_t> good;
    cv::imencode(".bmp", colour_pattern(40, 30), good);
    const std::vector<std::uint8_t> stub = {'B', 'M', 1, 2};
    const ImageU8 expected = decode_grey(good.data(), good.size(), "good.bmp");
    std::vector<std::thread> threads;
    std::atomic<int> wrong{0};
    const std::string err = stderr_of([&] {
        for (int t = 0; t < 4; ++t) {
            threads.emplace_back([&, t] {
                for (int i = 0; i < 200; ++i) {
                    if ((i + t) % 2 == 0) {
                        if (decode_grey(good.data(), good.size(), "good.bmp").data != expected.data)
                            ++wrong;
                        continue;
                    }
                    try {
                        decode_grey(stub.data(), stub.size(), "stub.bmp");
                        ++wrong;
                    } catch (const InputError& e) {
                        if (std::string(e.what()).find("'stub.bmp'") == std::string::npos) ++wrong;
                    }
                }
            });
        }
        for (auto& th : threads) th.join();
    });
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_EQ(err, "");
}

TEST(LoadGrey, OversizedImagesAreRefusedFromTheHeader) {
    // A PNG header claiming 20000 x 20000 pixels, and nothing more: refused before decoding.
    std::vector<std::uint8_t> png;
    cv::imencode(".png", cv::Mat(4, 4, CV_8U, cv::Scalar(9)), png);
    auto put32 = [&](std::size_t at, std::uint32_t v) {
        for (int i = 0; i < 4; ++i) png[at + i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
    };
    put32(16, 20000);
    put32(20, 20000);
    put32(29, static_cast<std::uint32_t>(crc32(0, png.data() + 12, 17)));
    expect_rejected(png, "huge.png", "is 20000x20000, more than the 268435456 pixels allowed");
    // Any shape within the pixel count is fine, and the count is a parameter.
    std::vector<std::uint8_t> wide;
    cv::imencode(".jpg", cv::Mat(2, 3000, CV_8U, cv::Scalar(100)), wide);
    EXPECT_EQ(decode_grey(wide.data(), wide.size(), "wide.jpg").width, 3000);
    try {
        decode_grey(wide.data(), wide.size(), "wide.jpg", 5000);
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "image 'wide.jpg' is 3000x2, more than the 5000 pixels allowed");
    }
}

}  // namespace
}  // namespace binofeat
