#include "explore_run.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "io/files.hpp"
#include "stop_signals.hpp"

extern char** environ;

namespace binofeat::explore {

namespace {

enum class Kind { point, parallel, sbatch };
struct Child {
    pid_t pid;
    Kind kind;
};
std::mutex g_mutex;
std::vector<Child> g_children;
std::string g_slurm_job;     // the job's id once sbatch has said it
std::atomic<int> g_stop{0};  // the first stop signal
std::mutex g_write_mutex;    // held while a result file is written (a second signal waits)

constexpr int kInherit = -1, kDevNull = -2;

// Starts argv (PATH searched) in a new process group, with the stop signals at their defaults
// and unblocked (this program blocks them in its own threads), stdin from /dev/null, and stdout
// and stderr to the given descriptors (kInherit, kDevNull or an open one).
pid_t spawn(const std::vector<std::string>& argv, int out, int err) {
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
    for (const auto& [fd, to] : {std::pair{1, out}, std::pair{2, err}}) {
        if (to == kDevNull) posix_spawn_file_actions_addopen(&files, fd, "/dev/null", O_WRONLY, 0);
        if (to >= 0) posix_spawn_file_actions_adddup2(&files, to, fd);
    }
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(
        &attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    posix_spawnattr_setpgroup(&attr, 0);
    sigset_t none, defaults;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    sigemptyset(&defaults);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaddset(&defaults, s);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, args[0], &files, &attr, args.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) throw std::runtime_error("cannot run '" + argv[0] + "': " + std::strerror(rc));
    return pid;
}

// The exit code of a child (128 + the signal that ended it).
int reap(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return 128;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read_all(int fd) {
    std::string text;
    char buf[4096];
    for (ssize_t n; (n = read(fd, buf, sizeof buf)) != 0;) {
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) break;
        text.append(buf, static_cast<std::size_t>(n));
    }
    return text;
}

// Starts argv as a child the stop signals reach, unless one has come (then -1). Under g_mutex,
// so a child is either started and told or not started at all.
pid_t start_child(const std::vector<std::string>& argv, Kind kind, int out, int err) {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (g_stop != 0) return -1;
    const pid_t pid = spawn(argv, out, err);
    g_children.push_back({pid, kind});
    return pid;
}

// Waits for a child of start_child, forgets it and returns its exit code. It is forgotten before
// it is reaped, so a signal never goes to a process that took its number.
int wait_child(pid_t pid) {
    siginfo_t info{};
    while (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
    }
    {
        std::lock_guard<std::mutex> lock(g_mutex);
        g_children.erase(std::remove_if(g_children.begin(), g_children.end(),
                                        [pid](const Child& c) { return c.pid == pid; }),
                         g_children.end());
    }
    return reap(pid);
}

void cancel_slurm_job() {  // under g_mutex
    if (g_slurm_job.empty()) return;
    std::string output;
    try {
        if (run({"scancel", g_slurm_job}, output) != 0)
            std::fprintf(stderr, "binofeat-explore: scancel %s: %s\n", g_slurm_job.c_str(),
                         trim(output).c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "binofeat-explore: %s\n", e.what());
    }
}

// GNU parallel (20221122, Debian 12's) takes SIGHUP as "start no new jobs, let the running ones
// finish" and SIGTERM as "stop the running jobs now".
void forward(int sig, bool again) {  // under g_mutex
    for (const Child& c : g_children) {
        if (c.kind == Kind::point) kill(-c.pid, sig);
        if (c.kind == Kind::parallel) kill(c.pid, again ? SIGTERM : SIGHUP);
    }
    cancel_slurm_job();
}

// The first signal: no new point, the running ones told, the results gathered when they have
// stopped (main). A second one: told again (binofeat-sim then stops at once), and this program
// ends at once, after a result file being written is whole.
void on_stop_signal(int sig) {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (g_stop == 0) {
        g_stop = sig;
        std::size_t points = 0;
        bool parallel = false, slurm = false;
        for (const Child& c : g_children) {
            points += c.kind == Kind::point;
            parallel = parallel || c.kind == Kind::parallel;
            slurm = slurm || c.kind == Kind::sbatch;
        }
        const std::string what = points > 0 ? "the " + std::to_string(points) +
                                                  " running stop after their frame in progress"
                                 : parallel ? "GNU parallel lets the running ones finish"
                                 : slurm    ? "cancelling the Slurm job " + g_slurm_job
                                            : "none is running";
        std::fprintf(stderr,
                     "%sbinofeat-explore: %s: starting no more points; %s (again: at once)\n",
                     isatty(STDERR_FILENO) == 1 ? "\n" : "", cli::signal_name(sig), what.c_str());
        forward(sig, false);
        return;
    }
    forward(sig, true);
    std::lock_guard<std::mutex> writing(g_write_mutex);
    std::fprintf(stderr,
                 "%sbinofeat-explore: %s again: the running points stop at once; the results are "
                 "not gathered (run the same command again to resume)\n",
                 isatty(STDERR_FILENO) == 1 ? "\n" : "", cli::signal_name(sig));
    std::fflush(stderr);
    _exit(128 + sig);
}

}  // namespace

void watch_stop_signals() {
    cli::watch_stop_signals(on_stop_signal);
}

int stop_signal() {
    return g_stop;
}

bool exists(const std::string& p) {
    struct stat st {};
    return stat(p.c_str(), &st) == 0;
}

bool is_folder(const std::string& p) {
    struct stat st {};
    return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool is_file(const std::string& p) {
    struct stat st {};
    return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool is_empty_folder(const std::string& p) {
    DIR* dir = opendir(p.c_str());
    if (dir == nullptr) return false;
    bool empty = true;
    for (const dirent* e; empty && (e = readdir(dir)) != nullptr;)
        empty = std::strcmp(e->d_name, ".") == 0 || std::strcmp(e->d_name, "..") == 0;
    closedir(dir);
    return empty;
}

FileIdentity identity(const std::string& p) {
    struct stat st {};
    FileIdentity id;
    if (stat(p.c_str(), &st) != 0) return id;
    id.bytes = static_cast<long long>(st.st_size);
    id.mtime_ns = static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
    return id;
}

std::string content_hash(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) return "";
    std::uint64_t hash = 14695981039346656037ULL;  // FNV-1a, 64 bits
    std::vector<char> buf(1 << 16);
    while (in) {
        in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
        for (std::streamsize i = 0; i < in.gcount(); ++i) {
            hash ^= static_cast<unsigned char>(buf[static_cast<std::size_t>(i)]);
            hash *= 1099511628211ULL;
        }
    }
    if (in.bad()) return "";
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
    return text;
}

std::string absolute_path(const std::string& p) {
    char* r = realpath(p.c_str(), nullptr);
    if (r == nullptr) return p;
    std::string s = r;
    std::free(r);
    return s;
}

std::string slurp(const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string in_path(const std::string& program) {
    const char* path = std::getenv("PATH");
    std::stringstream ss(path ? path : "/usr/bin:/bin");
    for (std::string dir; std::getline(ss, dir, ':');) {
        const std::string p = (dir.empty() ? "." : dir) + "/" + program;
        if (is_file(p) && access(p.c_str(), X_OK) == 0) return p;
    }
    return "";
}

std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

int run(const std::vector<std::string>& argv, std::string& output) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("cannot create a pipe");
    pid_t pid = 0;
    try {
        pid = spawn(argv, fds[1], fds[1]);
    } catch (...) {
        close(fds[0]);
        close(fds[1]);
        throw;
    }
    close(fds[1]);
    output = read_all(fds[0]);
    close(fds[0]);
    return reap(pid);
}

int run_quietly(const std::vector<std::string>& argv) {
    return reap(spawn(argv, kDevNull, kInherit));
}

void write_atomically(const std::string& path, const std::string& content) {
    std::lock_guard<std::mutex> lock(g_write_mutex);
    binofeat::write_file_atomically(path, content);
}

void run_local(const std::vector<std::string>& todo, int jobs, std::size_t skipped) {
    using Clock = std::chrono::steady_clock;
    std::size_t next = 0, finished = 0, running = 0;
    std::string error;
    const auto t0 = Clock::now();
    const bool terminal = isatty(STDERR_FILENO) == 1;
    auto last_line = t0 - std::chrono::hours(1);
    // Under g_mutex. A terminal's line is rewritten at every change; anything else (a log, a
    // pipe) gets a plain line at most every 5 seconds, and the last one.
    auto progress = [&](bool last) {
        const auto now = Clock::now();
        if (!terminal && !last && now - last_line < std::chrono::seconds(5)) return;
        last_line = now;
        const double elapsed = std::chrono::duration<double>(now - t0).count();
        char line[160];
        if (last) {
            std::snprintf(line, sizeof line, "%zu done (%zu skipped) in %.0f s", finished + skipped,
                          skipped, elapsed);
        } else {
            const std::size_t left = todo.size() - finished - running;
            int n =
                std::snprintf(line, sizeof line, "%zu done (%zu skipped), %zu running, %zu left",
                              finished + skipped, skipped, running, left);
            if (finished > 0 && n > 0)  // the ETA once a point has finished
                std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ", ETA %.0f s",
                              elapsed / static_cast<double>(finished) *
                                  static_cast<double>(todo.size() - finished));
        }
        std::fprintf(stderr, terminal ? "\rbinofeat-explore: %s\033[K%s" : "binofeat-explore: %s%s",
                     line, terminal && !last ? "" : "\n");
    };
    std::vector<std::thread> pool;
    for (int w = 0; w < jobs; ++w) {
        pool.emplace_back([&] {
            while (true) {
                pid_t pid = -1;
                {
                    std::unique_lock<std::mutex> lock(g_mutex);
                    if (next >= todo.size() || g_stop != 0 || !error.empty()) return;
                    const std::string& command = todo[next++];
                    lock.unlock();
                    try {
                        pid = start_child({"/bin/sh", "-c", command}, Kind::point, kInherit,
                                          kInherit);
                    } catch (const std::exception& e) {
                        lock.lock();
                        error = e.what();
                        return;
                    }
                    if (pid < 0) return;
                    lock.lock();
                    ++running;
                    progress(false);
                }
                wait_child(pid);
                std::lock_guard<std::mutex> lock(g_mutex);
                --running;
                ++finished;
                progress(false);
            }
        });
    }
    for (auto& t : pool) t.join();
    {
        std::lock_guard<std::mutex> lock(g_mutex);
        progress(true);
    }
    if (!error.empty()) throw std::runtime_error(error);
}

void run_parallel(const std::string& list, int jobs, const std::string& sshlogins,
                  const std::string& joblog) {
    const pid_t pid = start_child({"parallel", "--will-cite", "--jobs", std::to_string(jobs),
                                   "--sshloginfile", sshlogins, "--joblog", joblog, "::::", list},
                                  Kind::parallel, kDevNull, kInherit);
    const int rc = pid < 0 ? 0 : wait_child(pid);
    if (rc != 0 && g_stop == 0)
        std::fprintf(stderr, "binofeat-explore: parallel exited with %d\n", rc);
}

void run_slurm(const std::string& script, std::size_t tasks, const std::string& slurm_args) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("cannot create a pipe");
    pid_t pid = -1;
    try {
        pid = start_child({"/bin/sh", "-c",
                           "exec sbatch --parsable --wait --array=0-" + std::to_string(tasks - 1) +
                               " " + slurm_args + " " + quote(script)},
                          Kind::sbatch, fds[1], kInherit);
    } catch (...) {
        close(fds[0]);
        close(fds[1]);
        throw;
    }
    close(fds[1]);
    if (pid < 0) {
        close(fds[0]);
        return;
    }
    std::string line;
    for (char c; read(fds[0], &c, 1) == 1 && c != '\n';) line += c;
    {
        std::lock_guard<std::mutex> lock(g_mutex);
        g_slurm_job = trim(line.substr(0, line.find(';')));
        if (g_stop != 0) cancel_slurm_job();  // a signal came while sbatch was submitting
    }
    read_all(fds[0]);
    close(fds[0]);
    const int rc = wait_child(pid);
    if (rc != 0 && g_stop == 0)
        std::fprintf(stderr, "binofeat-explore: sbatch exited with %d\n", rc);
}

}  // namespace binofeat::explore
