// SIGINT, SIGTERM and SIGHUP taken by one watcher thread, whatever threads the libraries started
// before main (OpenBLAS's pthread build starts its workers from a constructor, with every signal
// unblocked). A mask set in main cannot reach threads that already exist, so a process-wide
// handler is installed instead: it only writes the signal's number into a pipe, which the watcher
// reads. The handler is async-signal-safe in whichever thread the kernel picks, and the watcher
// does the work (prints, sets flags, removes a staging folder, _exit) on a thread of its own.
// docs/signals.md.
#pragma once

#include <functional>

namespace binofeat::cli {

// Installs the handler and starts the watcher, which calls `on_signal(number)` for each signal,
// one at a time and in the order they came. Call once, first thing in main: the signals are
// blocked in the calling thread (and so in every thread it starts later) and unblocked in the
// watcher, so they land in the watcher or in a library's thread, never in one of the program's
// own. Throws std::runtime_error if the pipe or the handler cannot be set up.
void watch_stop_signals(std::function<void(int)> on_signal);

// "SIGINT", "SIGTERM", "SIGHUP".
const char* signal_name(int number);

}  // namespace binofeat::cli
