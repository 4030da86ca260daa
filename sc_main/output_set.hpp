// The output folder written as a set. A run writes into a staging folder beside --out
// (".NAME.binofeat-PID"), whose files take their place in --out only when the run has finished,
// so a failure, a crash or an interruption leaves --out as it was. Nothing but a run's own files
// is ever removed, moved or replaced: a folder that holds only a run's files is swapped with the
// staging folder in one step; one that also holds the user's files (notes, a report) keeps them
// where they are and gets the new files one rename each, stats.json last. A symbolic link --out
// is followed: the set is replaced inside the folder it names. docs/reading_results.md.
#pragma once

#include <string>
#include <vector>

namespace binofeat {

class OutputSet {
  public:
    // The files a run may write: the ones an earlier run left are replaced or removed.
    static const std::vector<std::string>& run_files();

    // Checks --out (a folder or nothing, not the working directory, a writable parent) and
    // creates the staging folder.
    explicit OutputSet(const std::string& out);
    // Unless committed: removes the staging folder and what was written into it.
    ~OutputSet();
    OutputSet(const OutputSet&) = delete;
    OutputSet& operator=(const OutputSet&) = delete;

    // The path of `name` in the staging folder (one of run_files()).
    std::string file(const std::string& name) const;
    const std::string& staging() const { return staging_; }
    const std::string& out() const { return out_; }
    // Writes a whole file into the staging folder.
    void write(const std::string& name, const std::string& content) const;
    // Puts the staging folder in --out's place.
    void commit();

    // For a stop at once (a second signal, from any thread): removes the live staging folder,
    // after a commit in progress has ended. True if --out is as it was (nothing was committed).
    static bool abandon();

  private:
    void remove_staging();
    std::string out_, staging_;
    bool committed_ = false;
};

}  // namespace binofeat
