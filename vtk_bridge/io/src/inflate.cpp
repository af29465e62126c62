#include "bsr_io/inflate.hpp"

#include <bzlib.h>
#include <zlib.h>

#include <algorithm>
#include <vector>

namespace bsr::io {

namespace {

constexpr std::size_t kChunk = std::size_t{1} << 18;

// Compressed bytes from a file or from memory, a chunk at a time.
struct Source {
  const File* file = nullptr;
  std::uint64_t offset = 0, left = 0;
  const unsigned char* mem = nullptr;
  std::vector<unsigned char> buffer;

  // The next chunk (empty at the end).
  std::pair<const unsigned char*, std::size_t> next() {
    if (left == 0) return {nullptr, 0};
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(left, kChunk));
    if (mem) {
      const unsigned char* p = mem;
      mem += n;
      left -= n;
      return {p, n};
    }
    buffer.resize(n);
    const std::size_t got = file->read_at(offset, buffer.data(), n);
    offset += got;
    left = got < n ? 0 : left - n;
    return {buffer.data(), got};
  }
};

// Counts the output against `expected` and hands it on.
struct Counter {
  const std::string& path;
  const char* what;
  std::uint64_t expected, produced = 0;
  const InflateSink& sink;

  void take(const unsigned char* p, std::size_t n) {
    if (n > expected - produced) {
      fail(path, std::string(what) + " inflate to more than the " + std::to_string(expected) +
                     " bytes the header declares");
    }
    produced += n;
    if (sink && n > 0) sink(p, n);
  }
  void finish() const {
    if (produced != expected) {
      fail(path, std::string(what) + " end early: they inflate to " + std::to_string(produced) +
                     " of the " + std::to_string(expected) + " bytes the header declares");
    }
  }
};

void run_zlib(Source& src, Codec codec, Counter& out) {
  const int bits = codec == Codec::Gzip ? 15 + 16 : codec == Codec::Zlib ? 15 : 15 + 32;
  z_stream z{};
  if (inflateInit2(&z, bits) != Z_OK) fail(out.path, "zlib cannot start");
  struct End {
    z_stream* z;
    ~End() { inflateEnd(z); }
  } end{&z};
  std::vector<unsigned char> buf(kChunk);
  bool ended = false;
  for (auto [p, n] = src.next(); n > 0; std::tie(p, n) = src.next()) {
    z.next_in = const_cast<unsigned char*>(p);
    z.avail_in = static_cast<uInt>(n);
    while (z.avail_in > 0) {
      if (ended) {
        // Another gzip member may follow; anything else after the stream is refused.
        if (codec != Codec::Gzip || z.next_in[0] != 0x1f) {
          fail(out.path, std::string(out.what) + " have bytes after the end of the stream");
        }
        inflateReset(&z);
        ended = false;
      }
      z.next_out = buf.data();
      z.avail_out = static_cast<uInt>(buf.size());
      const int r = inflate(&z, Z_NO_FLUSH);
      out.take(buf.data(), buf.size() - z.avail_out);
      if (r == Z_STREAM_END) {
        ended = true;
      } else if (r != Z_OK && r != Z_BUF_ERROR) {
        fail(out.path, std::string(out.what) + " are corrupt (zlib: " +
                           (z.msg ? quote(z.msg) : std::to_string(r)) + ")");
      } else if (r == Z_BUF_ERROR && z.avail_in > 0 && z.avail_out > 0) {
        fail(out.path, std::string(out.what) + " are corrupt (zlib makes no progress)");
      }
    }
  }
  // Output still held inside zlib once the input has run out.
  while (!ended) {
    z.next_in = nullptr;
    z.avail_in = 0;
    z.next_out = buf.data();
    z.avail_out = static_cast<uInt>(buf.size());
    const int r = inflate(&z, Z_NO_FLUSH);
    out.take(buf.data(), buf.size() - z.avail_out);
    if (r == Z_STREAM_END) break;
    if (buf.size() == z.avail_out) {
      fail(out.path, std::string(out.what) + " end early: the compressed stream is cut off");
    }
  }
  out.finish();
}

void run_bzip2(Source& src, Counter& out) {
  bz_stream b{};
  if (BZ2_bzDecompressInit(&b, 0, 0) != BZ_OK) fail(out.path, "bzip2 cannot start");
  struct End {
    bz_stream* b;
    ~End() { BZ2_bzDecompressEnd(b); }
  } end{&b};
  std::vector<char> buf(kChunk);
  bool ended = false;
  for (auto [p, n] = src.next(); n > 0 && !ended; std::tie(p, n) = src.next()) {
    b.next_in = reinterpret_cast<char*>(const_cast<unsigned char*>(p));
    b.avail_in = static_cast<unsigned>(n);
    while (b.avail_in > 0 && !ended) {
      b.next_out = buf.data();
      b.avail_out = static_cast<unsigned>(buf.size());
      const int r = BZ2_bzDecompress(&b);
      out.take(reinterpret_cast<unsigned char*>(buf.data()), buf.size() - b.avail_out);
      if (r == BZ_STREAM_END) {
        ended = true;
      } else if (r != BZ_OK) {
        fail(out.path,
             std::string(out.what) + " are corrupt (bzip2 error " + std::to_string(r) + ")");
      }
    }
  }
  while (!ended) {
    b.next_in = nullptr;
    b.avail_in = 0;
    b.next_out = buf.data();
    b.avail_out = static_cast<unsigned>(buf.size());
    const int r = BZ2_bzDecompress(&b);
    out.take(reinterpret_cast<unsigned char*>(buf.data()), buf.size() - b.avail_out);
    if (r == BZ_STREAM_END) break;
    if (r != BZ_OK || b.avail_out == buf.size()) {
      fail(out.path, std::string(out.what) + " end early: the compressed stream is cut off");
    }
  }
  out.finish();
}

void run(Source& src, Codec codec, std::uint64_t expected, const InflateSink& sink,
         const std::string& path, const char* what) {
  Counter out{path, what, expected, 0, sink};
  if (codec == Codec::Bzip2) {
    run_bzip2(src, out);
  } else {
    run_zlib(src, codec, out);
  }
}

}  // namespace

void inflate_file(const File& file, std::uint64_t offset, std::uint64_t length, Codec codec,
                  std::uint64_t expected, const InflateSink& sink, const char* what) {
  Source src;
  src.file = &file;
  src.offset = offset;
  const std::uint64_t avail = offset <= file.size() ? file.size() - offset : 0;
  src.left = std::min(length, avail);
  if (length != UINT64_MAX && length > avail) {
    fail(file.path(), std::string(what) + " end early: " + std::to_string(length) +
                          " compressed bytes declared, " + std::to_string(avail) + " there");
  }
  run(src, codec, expected, sink, file.path(), what);
}

void inflate_buffer(const unsigned char* data, std::size_t n, Codec codec, std::uint64_t expected,
                    const InflateSink& sink, const std::string& path, const char* what) {
  Source src;
  src.mem = data;
  src.left = n;
  run(src, codec, expected, sink, path, what);
}

}  // namespace bsr::io
