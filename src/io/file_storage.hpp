// Opening an OpenCV FileStorage (YAML, XML, JSON) on text from outside. OpenCV's parser is not
// hardened against malformed text: fuzzing found 17 bytes of YAML on which
// FileStorage::open never returns, and an XML header with NUL bytes that crashes it
// (docs/fuzzing.md). open_file_storage refuses, before OpenCV sees it, text with a NUL byte and
// the YAML that leads its parser into the loop, and makes whatever the parser throws a one-line
// problem.
#pragma once

#include <opencv2/core/persistence.hpp>
#include <string>

namespace binofeat {

struct StorageOpen {
    bool opened = false;
    std::string problem;  // why it did not open, one line ("" when it opened, and when OpenCV
                          // only returned false)
};

// fs.open(source, flags): `source` is a path, or the text itself with cv::FileStorage::MEMORY.
// A problem reads "cannot parse file (...)" with OpenCV's words, or ours for a NUL byte ("byte 14
// is NUL: ...") and for YAML that OpenCV 4.6's parser would loop on (yaml_structure_problem).
StorageOpen open_file_storage(cv::FileStorage& fs, const std::string& source, int flags);

// "" if `text` is not YAML ("%YAML" first, after an optional byte-order mark) or is YAML whose
// top level OpenCV's parser reads to its end; else the problem. OpenCV 4.6's YAML reader, when a
// top-level collection ends before the text does, steps three characters on, and loops forever
// if it stands on a '-' that does not open "---". A top-level collection ends early only if it
// starts indented (a line further left ends it) or at a "..." line, so both are refused: the
// first item must start in column 0, no line may start with "...", and "---" may only stand
// alone before the first item (as OpenCV writes it). OpenCV writes nothing else.
std::string yaml_structure_problem(const std::string& text);

}  // namespace binofeat
