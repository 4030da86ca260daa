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
#include <mutex>

#include "io/io.hpp"

namespace binofeat {

namespace fs = std::filesystem;

namespace {
// The live staging folder, for abandon(): the commit and the abandoning exclude each other.
std::mutex g_mutex;
std::string g_staging;
bool g_active = false;

// Staging folders of runs that were killed (their process is gone), beside `target`.
void clear_dead_staging(const fs::path& target) {
    const std::string prefix = "." + target.filename().string() + ".binofeat-";
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(target.parent_path(), ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind(prefix, 0) != 0) continue;
        const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
        if (pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
            fs::remove_all(e.path(), ec);
    }
}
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
    clear_dead_staging(target);
    fs::remove_all(staging_, ec);  // left by a killed run of the same process id
    if (mkdir(staging_.c_str(), 0777) != 0) {
        throw InputError("cannot create output directory '" + out + "': " + std::strerror(errno));
    }
    std::lock_guard<std::mutex> lk(g_mutex);
    g_staging = staging_;
    g_active = true;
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
    std::lock_guard<std::mutex> lk(g_mutex);
    if (g_active && g_staging == staging_) {
        g_active = false;
        g_staging.clear();  // nothing was committed: a signal now leaves --out as it was
    }
    std::error_code ec;
    fs::remove_all(staging_, ec);
}

bool OutputSet::abandon() {
    std::lock_guard<std::mutex> lk(g_mutex);
    if (!g_active) return g_staging.empty();  // nothing staged yet, or already committed
    std::error_code ec;
    fs::remove_all(g_staging, ec);
    g_active = false;
    return true;
}

void OutputSet::commit() {
    std::lock_guard<std::mutex> lk(g_mutex);  // abandon() waits for the commit to end
    struct stat st {};
    if (stat(out_.c_str(), &st) != 0) {
        if (std::rename(staging_.c_str(), out_.c_str()) != 0)
            throw InputError("cannot write '" + out_ + "': " + std::strerror(errno));
        committed_ = true;
        g_active = false;
        return;
    }
    // Swap the folders in one step where the file system can; otherwise move the old one
    // aside first (and back if the new one cannot take its place). The old folder ends at `old`.
    std::string old = staging_;
    if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, out_.c_str(), RENAME_EXCHANGE) != 0) {
        old = staging_ + ".old";
        if (std::rename(out_.c_str(), old.c_str()) != 0)
            throw InputError("cannot replace '" + out_ + "': " + std::strerror(errno));
        if (std::rename(staging_.c_str(), out_.c_str()) != 0) {
            const int err = errno;
            std::rename(old.c_str(), out_.c_str());
            throw InputError("cannot replace '" + out_ + "': " + std::strerror(err));
        }
    }
    committed_ = true;
    g_active = false;
    // What the earlier folder held besides a run's files goes back into the new one; a run's
    // files go. Anything that could not move stays where it is.
    const auto& ours = run_files();
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(old, ec)) {
        const std::string name = e.path().filename().string();
        const bool run_file = std::find(ours.begin(), ours.end(), name) != ours.end() ||
                              (name.rfind(".", 0) == 0 && name.size() > 4 &&
                               name.substr(name.size() - 4) == ".tmp");  // an older temporary
        std::error_code e2;
        if (run_file) {
            fs::remove(e.path(), e2);
        } else {
            fs::rename(e.path(), fs::path(out_) / name, e2);
        }
    }
    rmdir(old.c_str());
}

}  // namespace binofeat
