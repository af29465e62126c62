#pragma once
// Compressed data read in chunks, with the size the header declares as a hard bound: a
// stream that inflates past it (a bomb) or ends before it (a broken or truncated tail) is
// refused as soon as that is known, and memory never grows with the header's claim. With no
// sink the stream is only checked, in constant memory, so a reader can prove the data are
// whole before it allocates the destination. No ratio cap: bzip2 reaches 100,000:1 on a
// label map, and a bound on the output is the honest check.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "bsr_io/file_gate.hpp"

namespace bsr::io {

enum class Codec {
  Gzip,        // RFC 1952, members may follow one another
  Zlib,        // RFC 1950 (VTK XML blocks)
  GzipOrZlib,  // either, told by the header (MetaIO)
  Bzip2,
};

// Called with each inflated chunk, in order.
using InflateSink = std::function<void(const unsigned char* data, std::size_t n)>;

// Inflates `length` compressed bytes of `file` from `offset` (to the end of the file when
// length is UINT64_MAX); exactly `expected` bytes must come out. `what` names the data in
// messages ("gzip data"). Throws bsr::Error naming file.path().
void inflate_file(const File& file, std::uint64_t offset, std::uint64_t length, Codec codec,
                  std::uint64_t expected, const InflateSink& sink, const char* what);

// The same for bytes in memory; `path` names their file in messages.
void inflate_buffer(const unsigned char* data, std::size_t n, Codec codec, std::uint64_t expected,
                    const InflateSink& sink, const std::string& path, const char* what);

}  // namespace bsr::io
