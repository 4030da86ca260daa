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

bool is_run_file(const std::string& name) {
    const auto& ours = OutputSet::run_files();
    return std::find(ours.begin(), ours.end(), name) != ours.end();
}

// A temporary file of PendingFile's (".NAME.binofeat-PID.tmp").
bool is_temporary(const std::string& name) {
    return name.rfind(".", 0) == 0 && name.find(".binofeat-") != std::string::npos &&
           name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0;
}

// Removes what a run puts in a staging folder (its files and temporaries), then the folder if
// that emptied it: whatever else is there was not the run's and stays.
void remove_run_folder(const fs::path& folder) {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
        const std::string name = e.path().filename().string();
        std::error_code e2;
        if ((is_run_file(name) || is_temporary(name)) && !e.is_directory(e2) && !e2)
            fs::remove(e.path(), e2);
    }
    rmdir(folder.c_str());
}

// Staging folders of runs that were killed (their process is gone), beside `target`.
void clear_dead_staging(const fs::path& target) {
    const std::string prefix = "." + target.filename().string() + ".binofeat-";
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(target.parent_path(), ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind(prefix, 0) != 0) continue;
        char* end = nullptr;
        const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
        std::error_code e2;
        const std::string rest = end;  // "", or the suffix of a folder moved aside
        if (pid > 0 && (rest.empty() || rest == ".old" || rest == ".abandoned") &&
            e.is_directory(e2) && !e.is_symlink(e2) && kill(static_cast<pid_t>(pid), 0) != 0 &&
            errno == ESRCH)
            remove_run_folder(e.path());
    }
}

// A run file's name in --out taken by something binofeat-sim cannot replace with a file.
void check_run_file_names(const fs::path& target, const std::string& out) {
    for (const std::string& name : OutputSet::run_files()) {
        struct stat st {};
        if (lstat((target / name).c_str(), &st) == 0 && S_ISDIR(st.st_mode))
            throw InputError("'" + (fs::path(out) / name).string() +
                             "' is a folder, where binofeat-sim writes a file of that name");
    }
}

// True if `target` holds nothing but files of a run.
bool holds_only_run_files(const fs::path& target) {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(target, ec)) {
        std::error_code e2;
        if (!is_run_file(e.path().filename().string()) || e.is_directory(e2)) return false;
    }
    return !ec;
}
}  // namespace

const std::vector<std::string>& OutputSet::run_files() {
    static const std::vector<std::string> files = {"stats.json",
                                                   "stats_schema.json",
                                                   "config.cfg",
                                                   "features.csv",
                                                   "matches.csv",
                                                   "ethernet.pcap",
                                                   "trace.vcd",
                                                   "match_executor_rtl.vcd",
                                                   "feature_extractor_rtl.vcd",
                                                   "feature_extractor_rtl_L.vcd",
                                                   "feature_extractor_rtl_R.vcd"};
    return files;
}

OutputSet::OutputSet(const std::string& out) : out_(out) {
    std::error_code ec;
    fs::path target = fs::absolute(out, ec).lexically_normal();
    if (!target.has_filename()) target = target.parent_path();  // "dir/"
    struct stat st {};
    // A symbolic link is followed: the set is replaced inside the folder it names, and the link
    // and everything beside the folder stay as they are.
    if (lstat(target.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
        const fs::path real = fs::canonical(target, ec);
        if (ec) {
            throw InputError("--out '" + out + "' is a symbolic link to '" +
                             fs::read_symlink(target, ec).string() + "', which does not exist");
        }
        target = real;
    }
    const fs::path cwd = fs::current_path(ec);
    const auto [c, t] = std::mismatch(cwd.begin(), cwd.end(), target.begin(), target.end());
    if (t == target.end()) {
        throw InputError("--out '" + out +
                         "' is the working directory or holds it; name a folder " + "inside it");
    }
    if (stat(target.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode)) throw InputError("output path '" + out + "' is not a directory");
        if (access(target.c_str(), W_OK | X_OK) != 0)
            throw InputError("output directory '" + out + "' is not writable");
        check_run_file_names(target, out);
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
    remove_run_folder(staging_);  // left by a killed run of the same process id
    // Made and registered in one step: a signal that abandons the run finds it.
    std::lock_guard<std::mutex> lk(g_mutex);
    if (mkdir(staging_.c_str(), 0777) != 0) {
        throw InputError("cannot create output directory '" + out + "': " + std::strerror(errno));
    }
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
    write_file_atomically(file(name), content, out_ + "/" + name);
}

void OutputSet::remove_staging() {
    std::lock_guard<std::mutex> lk(g_mutex);
    if (g_active && g_staging == staging_) {
        g_active = false;
        g_staging.clear();  // nothing was committed: a signal now leaves --out as it was
    }
    remove_run_folder(staging_);
}

bool OutputSet::abandon() {
    std::lock_guard<std::mutex> lk(g_mutex);
    if (!g_active) return g_staging.empty();  // nothing staged yet, or already committed
    // Moved aside first, so that a file the run opens meanwhile cannot keep the folder alive.
    const std::string aside = g_staging + ".abandoned";
    remove_run_folder(std::rename(g_staging.c_str(), aside.c_str()) == 0 ? aside : g_staging);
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
    check_run_file_names(out_, out_);  // a folder made during the run
    if (holds_only_run_files(out_)) {
        // Nothing of the user's: the folders are swapped in one step where the file system can
        // (otherwise the old one is moved aside first, and back if the new one cannot take its
        // place), so a reader sees the old set or the new one. The folder keeps its mode.
        chmod(staging_.c_str(), st.st_mode & 07777);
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
        remove_run_folder(old);
        return;
    }
    // The folder holds the user's files too: they are not touched. The earlier run's files that
    // this run does not write go first, then each new file takes its name in one rename,
    // stats.json last: a set whose stats.json is new is whole.
    std::vector<std::string> staged;
    for (const std::string& name : run_files()) {
        if (stat(file(name).c_str(), &st) == 0) {
            if (name != "stats.json") staged.push_back(name);
        } else {
            const fs::path stale = fs::path(out_) / name;
            if (lstat(stale.c_str(), &st) == 0 && unlink(stale.c_str()) != 0)
                throw InputError("cannot replace '" + stale.string() +
                                 "': " + std::strerror(errno));
        }
    }
    if (stat(file("stats.json").c_str(), &st) == 0) staged.push_back("stats.json");
    for (const std::string& name : staged) {
        const fs::path to = fs::path(out_) / name;
        if (std::rename(file(name).c_str(), to.c_str()) != 0)
            throw InputError("cannot replace '" + to.string() + "': " + std::strerror(errno));
    }
    committed_ = true;
    g_active = false;
    remove_run_folder(staging_);
}

}  // namespace binofeat
