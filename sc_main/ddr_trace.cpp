#include "ddr_trace.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <mutex>
#include <vector>

#include "io/files.hpp"
#include "io/params.hpp"

namespace binofeat::sim {

namespace {

constexpr std::size_t kBufferBytes = 1 << 20;

// The temporary files being written, for abandon() (another thread).
std::mutex g_live_mutex;
std::vector<std::string> g_live;

void register_live(const std::string& path, bool live) {
    const std::lock_guard<std::mutex> lock(g_live_mutex);
    if (live) {
        g_live.push_back(path);
    } else if (const auto it = std::find(g_live.begin(), g_live.end(), path); it != g_live.end()) {
        g_live.erase(it);
    }
}

// Numbers as text without printf's parsing of its format (a run writes millions of them).
void append_decimal(std::string& line, std::uint64_t value) {
    char digits[20];
    const auto end = std::to_chars(digits, digits + sizeof digits, value).ptr;
    line.append(digits, end);
}

// At least `width` lower-case hex digits, after "0x".
void append_hex(std::string& line, std::uint64_t value, std::size_t width) {
    char digits[16];
    const auto end = std::to_chars(digits, digits + sizeof digits, value, 16).ptr;
    const auto length = static_cast<std::size_t>(end - digits);
    line += "0x";
    if (length < width) line.append(width - length, '0');
    line.append(digits, end);
}

bool is_folder(const std::string& path) {
    struct stat s {};
    return ::stat(path.c_str(), &s) == 0 && S_ISDIR(s.st_mode);
}

// The folder `path` is in ("." for a bare name).
std::string folder_of(const std::string& path) {
    const auto slash = path.rfind('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

// FILE, once checked: a file that can be made, or refused in one line before the run.
const std::string& checked_path(const std::string& csv, const std::string& stl) {
    const std::string option = "--ddr-trace '" + csv + "'";
    if (csv.empty() || csv.back() == '/') throw ParamError(option + ": names a folder, not a file");
    if (!is_folder(folder_of(csv)))
        throw ParamError(option + ": no folder '" + folder_of(csv) + "'");
    if (csv == stl) throw ParamError(option + ": ends in .stl, the name of the file beside it");
    if (is_folder(csv)) throw ParamError(option + ": is a folder");
    if (is_folder(stl)) throw ParamError(option + ": '" + stl + "' (its STL file) is a folder");
    return csv;
}

}  // namespace

std::string stl_path(const std::string& csv_path) {
    const auto slash = csv_path.rfind('/');
    const auto dot = csv_path.rfind('.');
    const std::size_t name = slash == std::string::npos ? 0 : slash + 1;
    // A name's leading dot (".trace") starts no extension.
    if (dot == std::string::npos || dot <= name) return csv_path + ".stl";
    return csv_path.substr(0, dot) + ".stl";
}

StreamedFile::StreamedFile(std::string path) : path_(std::move(path)) {
    const auto slash = path_.rfind('/');
    const std::string folder = slash == std::string::npos ? "" : path_.substr(0, slash + 1);
    const std::string name = slash == std::string::npos ? path_ : path_.substr(slash + 1);
    temporary_ =
        folder + "." + name + ".binofeat-" + std::to_string(static_cast<long>(getpid())) + ".tmp";
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) {
        error_ = write_error(path_, errno);
        published_ = true;  // nothing to remove
        return;
    }
    register_live(temporary_, true);
    buffer_.reserve(kBufferBytes);
}

StreamedFile::~StreamedFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!published_) {
        ::unlink(temporary_.c_str());
        register_live(temporary_, false);
    }
}

void StreamedFile::append(const char* text, std::size_t length) {
    if (!error_.empty()) return;  // the first failure stops the writing; finish() says it
    buffer_.append(text, length);
    if (buffer_.size() >= kBufferBytes) drain();
}

void StreamedFile::drain() {
    for (std::size_t done = 0; done < buffer_.size() && error_.empty();) {
        const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
        } else if (n == 0 || errno != EINTR) {
            error_ = write_error(path_, n == 0 ? EIO : errno);
        }
    }
    buffer_.clear();
}

std::string StreamedFile::finish() {
    if (fd_ < 0) return error_;
    if (error_.empty()) drain();
    // A file system may report a full disk only when the data reach it.
    if (error_.empty() && ::fsync(fd_) != 0 && errno != EINVAL) error_ = write_error(path_, errno);
    if (::close(fd_) != 0 && error_.empty() && errno != EINTR) error_ = write_error(path_, errno);
    fd_ = -1;
    return error_;
}

std::string StreamedFile::publish() {
    if (!error_.empty()) return error_;
    published_ = true;
    register_live(temporary_, false);
    if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
        const int error = errno;
        ::unlink(temporary_.c_str());
        return write_error(path_, error);
    }
    return "";
}

DdrTraceFiles::DdrTraceFiles(const std::string& path, double pl_mhz)
    : csv_path_(path),
      stl_path_(stl_path(path)),
      csv_(checked_path(csv_path_, stl_path_)),
      stl_file_(stl_path_) {
    for (const StreamedFile* file : {&csv_, &stl_file_})
        if (!file->error().empty()) throw ParamError("--ddr-trace: " + file->error());
    const std::string header = std::string(kDdrTraceHeader) + "\n";
    csv_.append(header.data(), header.size());
    // DRAMSys's trace player skips lines that start with '#'; its clock is a setting of its own
    // (the trace setup's clkMhz), so a comment states it.
    char mhz[40];
    std::snprintf(mhz, sizeof mhz, "%.9g", pl_mhz);
    const std::string comment =
        "# BinoFeat DDR trace (binofeat-sim --ddr-trace): the requests the ports handed the DDR "
        "controller, in that order.\n# Time stamps in cycles of the PL clock, " +
        std::string(mhz) + " MHz: play it with clkMhz " + mhz +
        ". Bytes and response times: the CSV beside it.\n";
    stl_file_.append(comment.data(), comment.size());
}

DdrTraceFiles::~DdrTraceFiles() = default;

void DdrTraceFiles::requested(const model::DdrTransaction& t) {
    pending_.push_back({t, false});
    ++transactions_;
    line_.clear();
    append_decimal(line_, t.cycle);
    line_ += t.write ? ":\twrite\t" : ":\tread\t";
    append_hex(line_, t.address, 1);
    line_ += '\n';
    stl_file_.append(line_.data(), line_.size());
}

void DdrTraceFiles::responded(const model::DdrTransaction& t) {
    if (t.sequence < first_pending_ || t.sequence - first_pending_ >= pending_.size()) return;
    Pending& row = pending_[t.sequence - first_pending_];
    row.t = t;
    row.answered = true;
    // The rows go out in the order the transactions were handed over: each once every earlier
    // one has its response (a few are in flight at a time).
    while (!pending_.empty() && pending_.front().answered) {
        write_row(pending_.front());
        pending_.pop_front();
        ++first_pending_;
    }
}

void DdrTraceFiles::write_row(const Pending& row) {
    const model::DdrTransaction& t = row.t;
    line_.clear();
    for (const std::uint64_t number : {t.cycle, t.time_ps, t.delta}) {
        append_decimal(line_, number);
        line_ += ',';
    }
    line_.append(t.port).append(",").append(t.master).append(",");
    if (t.has_id) append_decimal(line_, t.id);
    line_ += t.write ? ",write," : ",read,";
    append_hex(line_, t.address, 8);
    line_ += ',';
    append_decimal(line_, t.bytes);
    line_ += ',';
    if (row.answered) {
        append_decimal(line_, t.response_cycle);
        line_ += ',';
        append_decimal(line_, t.response_ps);
    } else {
        line_ += ',';
    }
    line_ += '\n';
    csv_.append(line_.data(), line_.size());
}

std::string DdrTraceFiles::finish() {
    for (const Pending& row : pending_) write_row(row);
    first_pending_ += pending_.size();
    pending_.clear();
    const std::string csv_error = csv_.finish();
    const std::string stl_error = stl_file_.finish();
    return csv_error.empty() ? stl_error : csv_error;
}

std::string DdrTraceFiles::publish() {
    if (std::string error = csv_.publish(); !error.empty()) return error;
    return stl_file_.publish();
}

void DdrTraceFiles::abandon() {
    const std::lock_guard<std::mutex> lock(g_live_mutex);
    for (const std::string& path : g_live) ::unlink(path.c_str());
    g_live.clear();
}

}  // namespace binofeat::sim
