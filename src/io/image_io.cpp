#include "io/image_io.hpp"

// Both C libraries report errors by longjmp; the checking functions below hold no C++ object
// with a destructor between setjmp and the library calls, so nothing is skipped by a jump.
#include <jpeglib.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <sstream>

#include "io/io.hpp"
#include "io/media.hpp"

namespace binofeat {
namespace {

// What a strict check found.
enum class Verdict { ok, corrupt, too_large };

struct CheckResult {
    Verdict verdict = Verdict::ok;
    std::uint64_t width = 0, height = 0;
    char message[JMSG_LENGTH_MAX + 64] = {};
};

void copy_message(CheckResult& r, const char* text) {
    std::snprintf(r.message, sizeof r.message, "%s", text);
}

// libjpeg: error_exit and warnings (emit_message at level -1) jump back with the message; trace
// messages (level >= 0) are dropped. Everything the library changes between setjmp and a jump
// lives in this struct, owned by the caller of the function that calls setjmp.
struct JpegCheck {
    jpeg_decompress_struct cinfo;
    jpeg_error_mgr mgr;
    std::jmp_buf jump;
    CheckResult* result;
    ImageU8* grey;  // gets the image where libjpeg alone gives what OpenCV would (plain_jpeg)
    bool decoded;   // it did
};

[[noreturn]] void jpeg_fail(j_common_ptr c) {
    auto* s = reinterpret_cast<JpegCheck*>(c->client_data);
    char text[JMSG_LENGTH_MAX];
    (*c->err->format_message)(c, text);
    copy_message(*s->result, text);
    s->result->verdict = Verdict::corrupt;
    std::longjmp(s->jump, 1);
}

void jpeg_message(j_common_ptr c, int level) {
    if (level < 0) jpeg_fail(c);
}

// Whether cv::imdecode(IMREAD_GRAYSCALE) of this JPEG is libjpeg's own grey output with its
// default settings (OpenCV 4.6 asks libjpeg for JCS_GRAYSCALE and changes nothing else): 8-bit
// YCbCr or grey, and no EXIF block (whose orientation OpenCV would apply). The others go to
// OpenCV.
bool plain_jpeg(const jpeg_decompress_struct& cinfo) {
    if (cinfo.data_precision != 8 || cinfo.num_components == 4) return false;
    if (cinfo.jpeg_color_space != JCS_YCbCr && cinfo.jpeg_color_space != JCS_GRAYSCALE)
        return false;
    for (jpeg_saved_marker_ptr m = cinfo.marker_list; m != nullptr; m = m->next)
        if (m->marker == JPEG_APP0 + 1 && m->data_length >= 6 &&
            std::memcmp(m->data, "Exif\0\0", 6) == 0)
            return false;
    return true;
}

// Decodes the whole JPEG stream up to EOI. A plain JPEG (plain_jpeg) is decoded into s.grey as
// OpenCV would decode it; any other, output discarded (grey where libjpeg can give it, so no
// colour conversion is spent on it).
void run_jpeg_check(JpegCheck& s, const std::uint8_t* data, std::size_t size,
                    std::uint64_t max_pixels) {
    jpeg_decompress_struct& cinfo = s.cinfo;
    cinfo.err = jpeg_std_error(&s.mgr);
    s.mgr.error_exit = jpeg_fail;
    s.mgr.emit_message = jpeg_message;
    cinfo.client_data = &s;  // jpeg_create_decompress keeps it
    if (setjmp(s.jump)) {
        jpeg_destroy_decompress(&cinfo);
        return;
    }
    jpeg_create_decompress(&cinfo);
    jpeg_mem_src(&cinfo, data, static_cast<unsigned long>(size));
    jpeg_save_markers(&cinfo, JPEG_APP0 + 1, 0xFFFF);
    jpeg_read_header(&cinfo, TRUE);
    CheckResult& r = *s.result;
    r.width = cinfo.image_width;
    r.height = cinfo.image_height;
    if (r.width * r.height > max_pixels) {
        r.verdict = Verdict::too_large;
        jpeg_destroy_decompress(&cinfo);
        return;
    }
    if (cinfo.jpeg_color_space == JCS_YCbCr || cinfo.jpeg_color_space == JCS_GRAYSCALE)
        cinfo.out_color_space = JCS_GRAYSCALE;
    if (s.grey != nullptr && plain_jpeg(cinfo)) {
        jpeg_start_decompress(&cinfo);
        ImageU8& img = *s.grey;
        img.width = static_cast<int>(cinfo.output_width);
        img.height = static_cast<int>(cinfo.output_height);
        img.data.resize(static_cast<std::size_t>(r.width * r.height));
        while (cinfo.output_scanline < cinfo.output_height) {
            JSAMPROW row = img.data.data() + std::size_t{cinfo.output_scanline} * r.width;
            jpeg_read_scanlines(&cinfo, &row, 1);
        }
        jpeg_finish_decompress(&cinfo);
        jpeg_destroy_decompress(&cinfo);
        s.decoded = true;
        return;
    }
    cinfo.dct_method = JDCT_IFAST;
    cinfo.do_fancy_upsampling = FALSE;
    jpeg_start_decompress(&cinfo);
    JSAMPARRAY row = (*cinfo.mem->alloc_sarray)(reinterpret_cast<j_common_ptr>(&cinfo), JPOOL_IMAGE,
                                                cinfo.output_width * cinfo.output_components, 1);
    while (cinfo.output_scanline < cinfo.output_height) jpeg_read_scanlines(&cinfo, row, 1);
    jpeg_finish_decompress(&cinfo);
    jpeg_destroy_decompress(&cinfo);
}

// True if `grey` holds the image (a plain JPEG), false if OpenCV must decode it.
bool check_jpeg(const std::uint8_t* data, std::size_t size, std::uint64_t max_pixels,
                CheckResult& r, ImageU8& grey) {
    JpegCheck s{};
    s.result = &r;
    s.grey = &grey;
    run_jpeg_check(s, data, size, max_pixels);
    return s.decoded && r.verdict == Verdict::ok;
}

// libpng: errors and warnings jump back with the message. As for JPEG, what changes after
// setjmp lives in this caller-owned struct.
struct PngCheck {
    const std::uint8_t* data;
    std::size_t size, pos;
    CheckResult* result;
    png_structp png;
    png_infop info;
    png_bytep row;
};

[[noreturn]] void png_fail(png_structp png, png_const_charp text) {
    auto* s = static_cast<PngCheck*>(png_get_error_ptr(png));
    copy_message(*s->result, text);
    s->result->verdict = Verdict::corrupt;
    png_longjmp(png, 1);
}

void png_warn(png_structp png, png_const_charp text) {
    png_fail(png, text);
}

void png_read_memory(png_structp png, png_bytep out, png_size_t n) {
    auto* s = static_cast<PngCheck*>(png_get_io_ptr(png));
    if (n > s->size - s->pos) png_error(png, "unexpected end of file");
    std::memcpy(out, s->data + s->pos, n);
    s->pos += n;
}

// Decodes every row of every pass and reads on to IEND, output discarded.
void run_png_check(PngCheck& s, std::uint64_t max_pixels) {
    CheckResult& r = *s.result;
    s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s, png_fail, png_warn);
    if (s.png == nullptr) {
        copy_message(r, "libpng cannot start");
        r.verdict = Verdict::corrupt;
        return;
    }
    s.info = png_create_info_struct(s.png);
    if (setjmp(png_jmpbuf(s.png))) {
        png_free(s.png, s.row);
        png_destroy_read_struct(&s.png, &s.info, nullptr);
        return;
    }
    if (s.info == nullptr) png_error(s.png, "libpng cannot start");
    png_set_read_fn(s.png, &s, png_read_memory);
    png_set_crc_action(s.png, PNG_CRC_ERROR_QUIT, PNG_CRC_ERROR_QUIT);
    png_set_benign_errors(s.png, 0);
    png_read_info(s.png, s.info);
    r.width = png_get_image_width(s.png, s.info);
    r.height = png_get_image_height(s.png, s.info);
    if (r.width * r.height > max_pixels) {
        r.verdict = Verdict::too_large;
        png_destroy_read_struct(&s.png, &s.info, nullptr);
        return;
    }
    const int passes = png_set_interlace_handling(s.png);
    png_read_update_info(s.png, s.info);
    s.row = static_cast<png_bytep>(png_malloc(s.png, png_get_rowbytes(s.png, s.info)));
    for (int pass = 0; pass < passes; ++pass)
        for (std::uint64_t y = 0; y < r.height; ++y) png_read_row(s.png, s.row, nullptr);
    png_read_end(s.png, nullptr);
    png_free(s.png, s.row);
    s.row = nullptr;
    png_destroy_read_struct(&s.png, &s.info, nullptr);
}

void check_png(const std::uint8_t* data, std::size_t size, std::uint64_t max_pixels,
               CheckResult& r) {
    PngCheck s{data, size, 0, &r, nullptr, nullptr, nullptr};
    run_png_check(s, max_pixels);
}

bool has_at(const std::uint8_t* data, std::size_t size, std::size_t at, const char* magic,
            std::size_t n) {
    return size >= at + n && std::memcmp(data + at, magic, n) == 0;
}

std::string one_line(std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

std::string size_text(std::uint64_t w, std::uint64_t h) {
    return std::to_string(w) + "x" + std::to_string(h);
}

// OpenCV 4.6's imdecode writes a decoder's exception to std::cerr itself ("imdecode_(''): can't
// read header: ..."), past its logging; while one of these lives, that text is kept here. One at
// a time in the process (the stream buffer is global), so concurrent decodes take turns.
class CerrCapture {
  public:
    CerrCapture() : lock_(mutex()), old_(std::cerr.rdbuf(text_.rdbuf())) {}
    ~CerrCapture() { std::cerr.rdbuf(old_); }
    CerrCapture(const CerrCapture&) = delete;
    CerrCapture& operator=(const CerrCapture&) = delete;
    // The captured message without OpenCV's source location ("... error: (-2:...) text in
    // function 'f'" gives "text").
    std::string reason() const {
        std::string s = one_line(text_.str());
        const auto error = s.find("error: (");
        if (error != std::string::npos) {
            const auto close = s.find(") ", error);
            if (close != std::string::npos) s = s.substr(close + 2);
        }
        const auto in_function = s.find(" in function");
        if (in_function != std::string::npos) s.resize(in_function);
        return s;
    }

  private:
    static std::mutex& mutex() {
        static std::mutex m;
        return m;
    }
    std::lock_guard<std::mutex> lock_;
    std::ostringstream text_;
    std::streambuf* old_;
};

[[noreturn]] void too_large(const std::string& name, std::uint64_t w, std::uint64_t h,
                            std::uint64_t max_pixels) {
    throw InputError("image '" + name + "' is " + size_text(w, h) + ", more than the " +
                     std::to_string(max_pixels) + " pixels allowed");
}

}  // namespace

const char* image_format(const std::uint8_t* data, std::size_t size) {
    auto is = [&](std::size_t at, const char* magic, std::size_t n) {
        return has_at(data, size, at, magic, n);
    };
    if (is(0, "\xFF\xD8\xFF", 3)) return "JPEG";
    if (is(0, "\x89PNG\r\n\x1A\n", 8)) return "PNG";
    if (is(0, "BM", 2)) return "BMP";
    if (is(0, "II*\0", 4) || is(0, "MM\0*", 4)) return "TIFF";
    if (size >= 3 && data[0] == 'P' && data[1] >= '1' && data[1] <= '7' && std::isspace(data[2]))
        return "PNM";
    if (is(0, "RIFF", 4) && is(8, "WEBP", 4)) return "WebP";
    return nullptr;
}

void quiet_libraries() {
    static std::once_flag once;
    std::call_once(once, [] {
        if (std::getenv("OPENCV_LOG_LEVEL") == nullptr)
            cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        // Read by OpenCV when its FFmpeg backend first starts: AV_LOG_QUIET.
        setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
        // Read by OpenCV's image decoders at their first use.
        setenv("OPENCV_IO_MAX_IMAGE_PIXELS", std::to_string(kMaxImagePixels).c_str(), 0);
    });
}

ImageU8 decode_grey(const std::uint8_t* data, std::size_t size, const std::string& name,
                    std::uint64_t max_pixels) {
    quiet_libraries();
    if (size == 0) throw InputError("image '" + name + "' is empty");
    if (size > 0x7fffffff) throw InputError("image '" + name + "' is larger than 2 GiB");
    const char* format = image_format(data, size);
    if (format == nullptr) {
        throw InputError("cannot decode image '" + name +
                         "': not a JPEG, PNG, BMP, TIFF, PNM or WebP file");
    }
    // OpenCV gives a file with these marks to GDCM or GDAL whatever its first bytes say, if the
    // decoder those name declines it (fuzzing found GDCM aborting the process on a bad one).
    if (has_at(data, size, 128, "DICM", 4) || has_at(data, size, 140, "DTED", 4)) {
        throw InputError("cannot decode image '" + name + "': a " + format +
                         " file with a DICOM or DTED mark, which OpenCV would misread");
    }
    CheckResult check;
    ImageU8 img;
    bool decoded = false;  // by libjpeg alone, as OpenCV would have (no plugin to load)
    if (format == std::string("JPEG")) {
        decoded = check_jpeg(data, size, max_pixels, check, img);
    } else if (format == std::string("PNG")) {
        check_png(data, size, max_pixels, check);
    }
    if (check.verdict == Verdict::corrupt) {
        throw InputError("image '" + name +
                         "' is truncated or corrupt: " + one_line(check.message));
    }
    if (check.verdict == Verdict::too_large) too_large(name, check.width, check.height, max_pixels);
    if (decoded) return img;

    img = ImageU8();
    std::string reason;
    bool not_8_bit = false;
    bool ok = false;
    {
        const Media& codecs = media();
        const CerrCapture capture;
        ok = codecs.decode_grey(data, size, img, reason, not_8_bit);
        reason = reason.empty() ? capture.reason() : one_line(reason);
    }
    if (!ok && not_8_bit) throw InputError("image '" + name + "' did not decode to 8-bit grey");
    if (!ok) {
        throw InputError("cannot decode image '" + name + "'" +
                         (reason.empty() ? "" : ": " + reason));
    }
    const auto w = static_cast<std::uint64_t>(img.width),
               h = static_cast<std::uint64_t>(img.height);
    if (w * h > max_pixels) too_large(name, w, h, max_pixels);
    return img;
}

ImageU8 load_grey(const std::string& path) {
    struct stat st {};
    if (access(path.c_str(), R_OK) != 0 || stat(path.c_str(), &st) != 0) {
        throw InputError("cannot read image '" + path + "': " + std::strerror(errno));
    }
    if (S_ISDIR(st.st_mode)) throw InputError("cannot read image '" + path + "': a directory");
    if (!S_ISREG(st.st_mode)) throw InputError("image '" + path + "' is not a regular file");
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(st.st_size));
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!in || in.peek() != std::char_traits<char>::eof()) {
        throw InputError("cannot read image '" + path + "': it changed while being read");
    }
    return decode_grey(bytes.data(), bytes.size(), path);
}

}  // namespace binofeat
