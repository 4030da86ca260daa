// Whole files: the error every input problem throws, and files written so that a reader sees
// the old one or the whole new one, never a part (no OpenCV, no SystemC: every program links
// it, binofeat-explore too).
#pragma once

#include <stdexcept>
#include <string>

namespace binofeat {

// Any input problem; the message is one line and names the file.
class InputError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// What a failed write(2), fsync(2), close(2) or rename(2) of `path` says, in one line: "cannot
// write 'PATH': the disk is full" for ENOSPC, the system's words otherwise.
std::string write_error(const std::string& path, int error);

// A whole file written under a temporary name beside `path` (".NAME.binofeat-PID.tmp"), every
// write checked and synced, then renamed onto `path` by publish(): readers see the old file or
// the whole new one, never a part, and a failure leaves `path` as it was. Destroyed
// unpublished, the temporary file is removed. It throws nothing: error() and publish() say
// what failed, so that the caller throws from its own frame (binofeat-sim does, after the
// simulation, where an exception from a deeper frame trips AddressSanitizer's false stack
// reports under SystemC).
class PendingFile {
  public:
    // Messages name the file as `shown` if given (a staging folder's file by its final place).
    PendingFile(std::string path, const std::string& content, std::string shown = "");
    ~PendingFile();
    PendingFile(const PendingFile&) = delete;
    PendingFile& operator=(const PendingFile&) = delete;
    // "" once the whole content is in the temporary file; else write_error()'s line.
    const std::string& error() const { return error_; }
    // Renames the temporary file onto `path`: "" done, else the line saying why not.
    std::string publish();
    const std::string& path() const { return path_; }

  private:
    std::string path_, temporary_, shown_, error_;
    bool published_ = false;
};

// PendingFile(path, content).publish().
void write_file_atomically(const std::string& path, const std::string& content,
                           const std::string& shown = "");

}  // namespace binofeat
