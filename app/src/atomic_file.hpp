#pragma once
#include <string>

namespace bsr::app {

// Writes text to path atomically: a temporary file in the same folder, flushed and closed,
// then renamed over the target, so a crash or a full disk never leaves half a file and an
// existing file stays as it was. Throws bsr::Error naming the file.
void write_file_atomically(const std::string& path, const std::string& text);

// The whole file through the gate (a regular file of at most 16 MiB); throws bsr::Error
// naming it if it cannot be read.
std::string read_file(const std::string& path, const char* what);

}  // namespace bsr::app
