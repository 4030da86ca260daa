// binofeat-sim --ddr-trace FILE: every transaction the ports hand the DDR controller, as the
// Ddr's observer sees it (models/ddr/ddr.hpp), written while the run goes into two files: FILE, a
// CSV with the request, its port and master and the response time the model gave it; and FILE
// with its extension replaced by .stl, the same requests in DRAMSys's trace-player format
// (docs/formats.md). binofeat-ddr-replay (ddr_replay.cpp) plays the CSV back into the model's
// own DDR and checks every response time.
//
// Both files are written under temporary names beside their places (".NAME.binofeat-PID.tmp",
// src/io/files.hpp's convention) and take their names only with publish(), after the output
// folder: a run that fails leaves neither, and an earlier trace stays as it was. Nothing throws
// once the simulation runs: a write that fails (a full disk) stops the writing and finish() says
// so in one line.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "ddr/ddr.hpp"

namespace binofeat::sim {

// The CSV's header line (without its newline), which the replay checks.
inline constexpr const char* kDdrTraceHeader =
    "cycle,time_ps,delta,port,master,id,command,address,bytes,response_cycle,response_ps";

// FILE with its extension (the last '.' of its name, if any) replaced by ".stl".
std::string stl_path(const std::string& csv_path);

// One file written in order under a temporary name, through a buffer of its own.
class StreamedFile {
  public:
    // Opens the temporary file beside `path`; error() says why it could not.
    explicit StreamedFile(std::string path);
    ~StreamedFile();
    StreamedFile(const StreamedFile&) = delete;
    StreamedFile& operator=(const StreamedFile&) = delete;
    void append(const char* text, std::size_t length);
    // Writes what is buffered, syncs and closes; "" done, else the one line saying why not.
    std::string finish();
    // Renames the temporary file onto its place; "" done, else why not.
    std::string publish();
    const std::string& error() const { return error_; }
    const std::string& temporary() const { return temporary_; }

  private:
    void drain();
    std::string path_, temporary_, buffer_, error_;
    int fd_ = -1;
    bool published_ = false;
};

class DdrTraceFiles final : public model::DdrObserver {
  public:
    // Checks FILE (its folder exists, neither FILE nor its .stl names a folder, FILE does not end
    // in .stl) and opens both temporary files; throws ParamError in one line before the run.
    // `pl_mhz` is the clock of both files' cycles.
    DdrTraceFiles(const std::string& path, double pl_mhz);
    ~DdrTraceFiles() override;

    void requested(const model::DdrTransaction& t) override;
    void responded(const model::DdrTransaction& t) override;

    // At the end of the simulation: writes the rows still waiting (a transaction the model had
    // not answered when the run ended has an empty response), then syncs and closes both files.
    // "" done, else the one line saying what failed.
    std::string finish();
    // Gives both files their names: "" done, else why not.
    std::string publish();
    // For a stop at once (a second signal, any thread): removes the live temporary files.
    static void abandon();

    const std::string& path() const { return csv_path_; }
    const std::string& stl() const { return stl_path_; }
    std::uint64_t transactions() const { return transactions_; }

  private:
    struct Pending {
        model::DdrTransaction t;
        bool answered = false;
    };
    void write_row(const Pending& row);

    std::string csv_path_, stl_path_;
    StreamedFile csv_, stl_file_;
    std::deque<Pending> pending_;  // from the oldest transaction without its row on
    std::uint64_t first_pending_ = 0;
    std::uint64_t transactions_ = 0;
    std::string line_;  // the line being written (its buffer reused)
};

}  // namespace binofeat::sim
