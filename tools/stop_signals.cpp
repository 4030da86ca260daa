#include "stop_signals.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

namespace binofeat::cli {

namespace {

int g_pipe[2] = {-1, -1};

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

// Runs in any thread: one write(2), errno kept.
extern "C" void forward_to_watcher(int number) {
    const int saved = errno;
    const unsigned char byte = static_cast<unsigned char>(number);
    [[maybe_unused]] const ssize_t n = write(g_pipe[1], &byte, 1);
    errno = saved;
}

sigset_t stop_set() {
    sigset_t set;
    sigemptyset(&set);
    for (int s : kStopSignals) sigaddset(&set, s);
    return set;
}

}  // namespace

const char* signal_name(int number) {
    return number == SIGTERM ? "SIGTERM" : number == SIGHUP ? "SIGHUP" : "SIGINT";
}

void watch_stop_signals(std::function<void(int)> on_signal) {
    if (g_pipe[0] >= 0) throw std::runtime_error("watch_stop_signals called twice");
    // Close-on-exec: the programs a sweep starts must not inherit the pipe.
    if (pipe2(g_pipe, O_CLOEXEC) != 0)
        throw std::runtime_error(std::string("cannot create the signal pipe: ") +
                                 std::strerror(errno));
    const sigset_t set = stop_set();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);  // this thread and the ones it starts later
    struct sigaction action {};
    action.sa_handler = forward_to_watcher;
    sigfillset(&action.sa_mask);   // one signal's write at a time
    action.sa_flags = SA_RESTART;  // the threads it lands in go on as before
    for (int s : kStopSignals)
        if (sigaction(s, &action, nullptr) != 0)
            throw std::runtime_error(std::string("cannot install the signal handler: ") +
                                     std::strerror(errno));
    std::thread([set, on_signal = std::move(on_signal)] {
        pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
        while (true) {
            unsigned char byte = 0;
            const ssize_t n = read(g_pipe[0], &byte, 1);
            if (n == 1) {
                on_signal(byte);
            } else if (n < 0 && errno != EINTR) {
                return;  // the pipe is gone: the process is ending
            }
        }
    }).detach();
}

}  // namespace binofeat::cli
