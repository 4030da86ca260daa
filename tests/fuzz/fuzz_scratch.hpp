// A scratch file for fuzz targets whose code under test reads a path: one per process, in
// /dev/shm where there is one (no disk traffic per input).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace binofeat::fuzz {

// The scratch files made, removed when the process exits normally.
struct ScratchFiles {
    std::vector<std::string> paths;
    ~ScratchFiles() {
        for (const std::string& p : paths) std::remove(p.c_str());
    }
};

// Writes the input to this process's scratch file (named `suffix`, e.g. "input.cfg") and
// returns its path.
inline std::string scratch_file(const std::uint8_t* data, std::size_t size,
                                const std::string& suffix) {
    static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    static ScratchFiles made;
    const std::string path = dir + "/binofeat_fuzz_" + std::to_string(getpid()) + "_" + suffix;
    bool known = false;
    for (const std::string& p : made.paths) known = known || p == path;
    if (!known) made.paths.push_back(path);
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        if (size > 0) std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    return path;
}

}  // namespace binofeat::fuzz
