// How binofeat-explore runs things: child processes that its stop signals reach, the three
// engines (local processes, GNU parallel, a Slurm job array), and whole-file writes.
//
// Every child starts in a process group of its own, so a terminal's Ctrl-C reaches only
// binofeat-explore, which decides what each child gets. The first SIGINT, SIGTERM or SIGHUP
// starts no new point and tells the running ones: a local point's process group gets the same
// signal (its shell traps it and waits for binofeat-sim, which stops at a frame boundary and
// exits 130/143/129, then records that exit code), GNU parallel gets SIGHUP (it starts no more
// jobs and lets the running ones finish), a Slurm job is cancelled (scancel: its running tasks
// get SIGTERM). A second signal tells them again (binofeat-sim then stops at once; parallel gets
// SIGTERM and stops its jobs) and ends binofeat-explore at once with 128 + the signal, after a
// result file being written is whole.
// docs/explore.md.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace binofeat::explore {

// Installs the stop-signal handling (cli::watch_stop_signals); call first thing in main.
void watch_stop_signals();
// The first stop signal that came (0: none).
int stop_signal();

// Runs argv (PATH searched) in a process group of its own to its end, stdin from /dev/null;
// its stdout and stderr go into `output`. Returns its exit code (128 + N if signal N ended it).
int run(const std::vector<std::string>& argv, std::string& output);
// The same with stdout to /dev/null and stderr to this program's.
int run_quietly(const std::vector<std::string>& argv);

// Up to `jobs` of `commands` (shell commands, one point each) at once, none after a stop signal.
// Progress on stderr: on a terminal one line rewritten in place, else a plain line at most every
// 5 seconds (and the last one); the ETA once a point has finished.
void run_local(const std::vector<std::string>& commands, int jobs, std::size_t skipped);
// The commands of the file `list` through GNU parallel on the ssh logins of `sshlogins`.
void run_parallel(const std::string& list, int jobs, const std::string& sshlogins,
                  const std::string& joblog);
// One array task per point of the batch script `script` (sbatch --wait), with `slurm_args`
// (shell words) added to sbatch's options.
void run_slurm(const std::string& script, std::size_t tasks, const std::string& slurm_args);

// Writes a whole file through a temporary file in its folder and a rename, every write checked:
// the file is the old one or the new one, never a part of either. Throws "cannot write 'PATH':
// the disk is full" (or the system's reason).
void write_atomically(const std::string& path, const std::string& content);

// A file's size and modification time (bytes -1: no such file).
struct FileIdentity {
    long long bytes = -1, mtime_ns = 0;
};
FileIdentity identity(const std::string& path);
// The 64-bit FNV-1a hash of a file's bytes, 16 hex digits ("" if it cannot be read).
std::string content_hash(const std::string& path);

// Small file helpers.
bool exists(const std::string& path);
bool is_file(const std::string& path);
bool is_folder(const std::string& path);
bool is_empty_folder(const std::string& path);
std::string slurp(const std::string& path);
// The path with every symbolic link and '..' resolved (as given if it does not exist).
std::string absolute_path(const std::string& path);
// The program's path if PATH has it, else "".
std::string in_path(const std::string& program);
// A shell word.
std::string quote(const std::string& s);
std::string trim(const std::string& s);

}  // namespace binofeat::explore
