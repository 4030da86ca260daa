#include "io/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace binofeat {

std::string write_error(const std::string& path, int error) {
    const std::string what = error == ENOSPC   ? "the disk is full"
                             : error == EDQUOT ? "the disk quota is used up"
                                               : std::strerror(error);
    return "cannot write '" + path + "': " + what;
}

PendingFile::PendingFile(std::string path, const std::string& content, std::string shown)
    : path_(std::move(path)), shown_(shown.empty() ? path_ : std::move(shown)) {
    const auto slash = path_.rfind('/');
    const std::string folder = slash == std::string::npos ? "" : path_.substr(0, slash + 1);
    const std::string name = slash == std::string::npos ? path_ : path_.substr(slash + 1);
    temporary_ =
        folder + "." + name + ".binofeat-" + std::to_string(static_cast<long>(getpid())) + ".tmp";
    const int fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) {
        error_ = write_error(shown_, errno);
        published_ = true;  // nothing to remove
        return;
    }
    int error = 0;
    for (std::size_t done = 0; done < content.size() && error == 0;) {
        const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
        } else if (n == 0 || errno != EINTR) {
            error = n == 0 ? EIO : errno;
        }
    }
    // A file system may report a full disk only when the data reach it.
    if (error == 0 && ::fsync(fd) != 0 && errno != EINVAL) error = errno;
    if (::close(fd) != 0 && error == 0 && errno != EINTR) error = errno;
    if (error != 0) {
        ::unlink(temporary_.c_str());
        error_ = write_error(shown_, error);
        published_ = true;
    }
}

PendingFile::~PendingFile() {
    if (!published_) ::unlink(temporary_.c_str());
}

std::string PendingFile::publish() {
    if (!error_.empty()) return error_;
    published_ = true;
    if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
        const int error = errno;
        ::unlink(temporary_.c_str());
        return write_error(shown_, error);
    }
    return "";
}

void write_file_atomically(const std::string& path, const std::string& content,
                           const std::string& shown) {
    PendingFile file(path, content, shown);
    if (std::string error = file.publish(); !error.empty()) throw InputError(error);
}

}  // namespace binofeat
