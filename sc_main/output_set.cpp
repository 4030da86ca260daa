#include "output_set.hpp"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io.hpp"

namespace binofeat {

namespace fs = std::filesystem;

namespace {
// The live staging folder, as plain characters a signal handler may use.
constexpr std::size_t kMaxFiles = 8;
char g_staging[PATH_MAX];
char g_files[kMaxFiles][PATH_MAX];
volatile sig_atomic_t g_active = 0;

void copy_path(char* dst, const std::string& src) {
    const std::size_t n = std::min(src.size(), static_cast<std::size_t>(PATH_MAX - 1));
    std::memcpy(dst, src.data(), n);
    dst[n] = '\0';
}

// Signals held off while a block of code runs (the commit).
class HoldSignals {
  public:
    HoldSignals() {
        sigset_t s;
        sigemptyset(&s);
        sigaddset(&s, SIGINT);
        sigaddset(&s, SIGTERM);
        sigprocmask(SIG_BLOCK, &s, &old_);
    }
    ~HoldSignals() { sigprocmask(SIG_SETMASK, &old_, nullptr); }

  private:
    sigset_t old_;
};
}  // namespace

const std::vector<std::string>& OutputSet::run_files() {
    static const std::vector<std::string> files = {"stats.json",  "config.cfg",    "features.csv",
                                                   "matches.csv", "ethernet.pcap", "trace.vcd"};
    return files;
}

OutputSet::OutputSet(const std::string& out) : out_(out) {
    std::error_code ec;
    const fs::path abs = fs::absolute(out, ec).lexically_normal();
    fs::path target = abs;
    if (!target.has_filename()) target = target.parent_path();  // "dir/"
    const fs::path cwd = fs::current_path(ec);
    const auto [c, t] = std::mismatch(cwd.begin(), cwd.end(), target.begin(), target.end());
    if (t == target.end()) {
        throw InputError("--out '" + out +
                         "' is the working directory or holds it; name a folder " + "inside it");
    }
    struct stat st {};
    if (stat(target.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode)) throw InputError("output path '" + out + "' is not a directory");
        if (access(target.c_str(), W_OK | X_OK) != 0)
            throw InputError("output directory '" + out + "' is not writable");
    }
    const fs::path parent = target.parent_path();
    if (stat(parent.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
        throw InputError("cannot create output directory '" + out + "': '" + parent.string() +
                         "' does not exist");
    }
    if (access(parent.c_str(), W_OK | X_OK) != 0)
        throw InputError("cannot create output directory '" + out + "': '" + parent.string() +
                         "' is not writable");
    out_ = target.string();
    staging_ = (parent / ("." + target.filename().string() + ".binofeat-" +
                          std::to_string(static_cast<long>(getpid()))))
                   .string();
    fs::remove_all(staging_, ec);  // left by a killed run of the same process id
    if (mkdir(staging_.c_str(), 0777) != 0) {
        throw InputError("cannot create output directory '" + out + "': " + std::strerror(errno));
    }
    copy_path(g_staging, staging_);
    const auto& names = run_files();
    for (std::size_t i = 0; i < names.size() && i < kMaxFiles; ++i)
        copy_path(g_files[i], file(names[i]));
    g_active = 1;
}

OutputSet::~OutputSet() {
    if (!committed_) remove_staging();
}

std::string OutputSet::file(const std::string& name) const {
    return staging_ + "/" + name;
}

void OutputSet::write(const std::string& name, const std::string& content) const {
    std::ofstream f(file(name), std::ios::binary | std::ios::trunc);
    f.write(content.data(), static_cast<std::streamsize>(content.size()));
    f.close();
    if (!f) throw InputError("cannot write '" + out_ + "/" + name + "'");
}

void OutputSet::remove_staging() {
    g_active = 0;
    std::error_code ec;
    fs::remove_all(staging_, ec);
}

void OutputSet::remove_staging_from_signal() {
    if (!g_active) return;
    for (std::size_t i = 0; i < kMaxFiles; ++i)
        if (g_files[i][0] != '\0') unlink(g_files[i]);
    rmdir(g_staging);
}

void OutputSet::commit() {
    HoldSignals hold;
    struct stat st {};
    if (stat(out_.c_str(), &st) != 0) {
        if (std::rename(staging_.c_str(), out_.c_str()) != 0)
            throw InputError("cannot write '" + out_ + "': " + std::strerror(errno));
        committed_ = true;
        g_active = 0;
        return;
    }
    // Swap the folders in one step where the file system can; otherwise move the old one
    // aside first. Either way the old folder ends at `old`.
    std::string old = staging_;
    if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, out_.c_str(), RENAME_EXCHANGE) != 0) {
        old = staging_ + ".old";
        if (std::rename(out_.c_str(), old.c_str()) != 0 ||
            std::rename(staging_.c_str(), out_.c_str()) != 0) {
            throw InputError("cannot replace '" + out_ + "': " + std::strerror(errno));
        }
    }
    committed_ = true;
    g_active = 0;
    // What the earlier folder held besides a run's files goes back into the new one.
    const auto& ours = run_files();
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(old, ec)) {
        const std::string name = e.path().filename().string();
        if (std::find(ours.begin(), ours.end(), name) != ours.end()) continue;
        if (name.rfind(".", 0) == 0 && name.size() > 4 && name.substr(name.size() - 4) == ".tmp")
            continue;  // an earlier version's temporary file
        fs::rename(e.path(), fs::path(out_) / name, ec);
    }
    fs::remove_all(old, ec);
    if (old != staging_) fs::remove_all(staging_, ec);
}

}  // namespace binofeat
