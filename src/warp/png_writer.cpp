#include "warp/png_writer.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "core/located_error.h"

namespace deflect::warp {
namespace {

void put32(std::vector<unsigned char>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<unsigned char>(x >> s));
}

class File {
 public:
  explicit File(const std::filesystem::path& path) : path_(path), f_(std::fopen(path.c_str(), "wb")) {
    if (!f_) fail();
    std::setvbuf(f_, nullptr, _IOFBF, std::size_t{1} << 20);
  }
  ~File() {
    if (f_) std::fclose(f_);
  }
  void write(const void* data, std::size_t n) {
    if (n > 0 && std::fwrite(data, 1, n, f_) != n) fail();
  }
  // A chunk: length, type, data, CRC-32 of type and data.
  void chunk(const char* type, const unsigned char* data, std::size_t n) {
    std::vector<unsigned char> head;
    put32(head, static_cast<std::uint32_t>(n));
    head.insert(head.end(), type, type + 4);
    uLong crc = crc32_z(0, head.data() + 4, 4);
    if (n > 0) crc = crc32_z(crc, data, n);  // (a null buffer would reset the CRC)
    write(head.data(), head.size());
    write(data, n);
    std::vector<unsigned char> tail;
    put32(tail, static_cast<std::uint32_t>(crc));
    write(tail.data(), tail.size());
  }
  void close() {
    std::FILE* f = f_;
    f_ = nullptr;
    if (std::fclose(f) != 0) fail();
  }

 private:
  [[noreturn]] void fail() {
    throw LocatedError(path_.string() + ": error: cannot write (" + std::strerror(errno) + ")");
  }
  std::filesystem::path path_;
  std::FILE* f_;
};

// A byte buffer that grows without zero-filling: chunk buffers are reused
// from batch to batch, and clearing a megabyte that is about to be
// overwritten cost as much as filtering it.
struct Bytes {
  std::unique_ptr<unsigned char[]> data;
  std::size_t size = 0, capacity = 0;
  void resize(std::size_t n) {
    if (n > capacity) {
      data.reset(new unsigned char[n]);
      capacity = n;
    }
    size = n;
  }
};

struct Chunk {
  int y0 = 0, y1 = 0;
  bool last = false;
  Bytes deflated;
  uLong adler = 1;  // of the filtered bytes
  std::size_t raw = 0;
};

// Filter type 2 ("up") for rows [y0, y1): each byte minus the byte above it
// (zero above the first row), 16-bit samples as PNG's big-endian bytes.
void filter_rows(const PixelBuffer& image, int y0, int y1, Bytes& out) {
  const std::size_t rb = image.row_bytes();
  out.resize((rb + 1) * static_cast<std::size_t>(y1 - y0));
  const std::vector<unsigned char> zeros(y0 == 0 ? rb : 0, 0);
  for (int y = y0; y < y1; ++y) {
    unsigned char* o = out.data.get() + (rb + 1) * static_cast<std::size_t>(y - y0);
    *o++ = 2;
    const auto* cur = reinterpret_cast<const unsigned char*>(image.row(y));
    const auto* up = y > 0 ? reinterpret_cast<const unsigned char*>(image.row(y - 1)) : zeros.data();
    if (image.layout().type == SampleType::U8) {
      for (std::size_t i = 0; i < rb; ++i) o[i] = static_cast<unsigned char>(cur[i] - up[i]);
    } else {
      // Little-endian in memory: byte 1 of each sample is PNG's first.
      for (std::size_t i = 0; i < rb; i += 2) {
        o[i] = static_cast<unsigned char>(cur[i + 1] - up[i + 1]);
        o[i + 1] = static_cast<unsigned char>(cur[i] - up[i]);
      }
    }
  }
}

// One zlib stream and filter buffer per thread, reset for each chunk rather
// than set up anew (zlib's state is a few hundred kilobytes).
class Deflater {
 public:
  explicit Deflater(int level) {
    // Raw deflate (no zlib header): header and checksum are written once
    // for the whole stream.
    if (deflateInit2(&z_, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
      throw std::runtime_error("png: cannot start zlib");
  }
  ~Deflater() { deflateEnd(&z_); }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;

  void run(const PixelBuffer& image, Chunk& c) {
    filter_rows(image, c.y0, c.y1, raw_);
    c.raw = raw_.size;
    c.adler = adler32_z(1, raw_.data.get(), raw_.size);
    deflateReset(&z_);
    c.deflated.resize(deflateBound(&z_, static_cast<uLong>(raw_.size)) + 64);
    z_.next_in = raw_.data.get();
    z_.avail_in = static_cast<uInt>(raw_.size);
    z_.next_out = c.deflated.data.get();
    z_.avail_out = static_cast<uInt>(c.deflated.size);
    // Not the last chunk: end on a byte boundary, without the final-block bit.
    const int rc = deflate(&z_, c.last ? Z_FINISH : Z_SYNC_FLUSH);
    const bool ok = c.last ? rc == Z_STREAM_END : (rc == Z_OK && z_.avail_in == 0 && z_.avail_out > 0);
    if (!ok) throw std::runtime_error("png: zlib could not compress a chunk");
    c.deflated.size = z_.total_out;
  }

 private:
  z_stream z_{};
  Bytes raw_;
};

void write_header(File& file, const PixelLayout& layout, int level, const PngMetadata& meta) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  file.write(kSignature, 8);
  static const unsigned char kColourType[5] = {0, 0, 4, 2, 6};  // grey, grey+alpha, RGB, RGBA
  std::vector<unsigned char> ihdr;
  put32(ihdr, static_cast<std::uint32_t>(layout.width));
  put32(ihdr, static_cast<std::uint32_t>(layout.height));
  ihdr.push_back(layout.type == SampleType::U8 ? 8 : 16);
  ihdr.push_back(kColourType[layout.channels]);
  ihdr.insert(ihdr.end(), {0, 0, 0});  // deflate, adaptive filtering, not interlaced
  file.chunk("IHDR", ihdr.data(), ihdr.size());
  if (!meta.icc.empty()) {
    std::vector<unsigned char> iccp = {'I', 'C', 'C', ' ', 'p', 'r', 'o', 'f', 'i', 'l', 'e', 0, 0};
    uLongf n = compressBound(static_cast<uLong>(meta.icc.size()));
    std::vector<unsigned char> z(n);
    if (compress2(z.data(), &n, meta.icc.data(), static_cast<uLong>(meta.icc.size()), std::max(level, 1)) == Z_OK) {
      iccp.insert(iccp.end(), z.begin(), z.begin() + static_cast<std::ptrdiff_t>(n));
      file.chunk("iCCP", iccp.data(), iccp.size());
    }
  } else if (meta.srgb) {
    const unsigned char intent = 0;
    file.chunk("sRGB", &intent, 1);
  } else if (meta.gamma > 0 && meta.gamma < 42949.0) {  // stored as gamma x 100000 in 32 bits
    std::vector<unsigned char> gama;
    put32(gama, static_cast<std::uint32_t>(std::lround(meta.gamma * 100000.0)));
    file.chunk("gAMA", gama.data(), gama.size());
  }
  if (meta.density_x > 0 && meta.density_y > 0) {
    std::vector<unsigned char> phys;
    put32(phys, meta.density_x);
    put32(phys, meta.density_y);
    phys.push_back(meta.density_per_metre ? 1 : 0);
    file.chunk("pHYs", phys.data(), phys.size());
  }
  for (const auto& [key, value] : meta.text) {
    const bool ascii = std::all_of(value.begin(), value.end(), [](char c) { return c != 0 && (c & 0x80) == 0; });
    std::vector<unsigned char> text(key.begin(), key.end());
    text.push_back(0);
    // iTXt: no compression, no language tag, no translated keyword, then UTF-8.
    if (!ascii) text.insert(text.end(), {0, 0, 0, 0});
    text.insert(text.end(), value.begin(), value.end());
    file.chunk(ascii ? "tEXt" : "iTXt", text.data(), text.size());
  }
}

}  // namespace

bool png_writer_handles(const PixelLayout& layout) {
  return (layout.type == SampleType::U8 || layout.type == SampleType::U16) && layout.channels >= 1 &&
         layout.channels <= 4;
}

void write_png_parallel(const PixelBuffer& image, const std::filesystem::path& path, int level,
                        const PngMetadata& metadata, RowProgress* progress) {
  if (!png_writer_handles(image.layout())) throw std::invalid_argument("write_png_parallel: unsupported layout");
  level = std::clamp(level, 0, 9);
  File file(path);
  write_header(file, image.layout(), level, metadata);

  const int h = image.height();
  const int rows_per_chunk = static_cast<int>(std::clamp<std::size_t>((std::size_t{1} << 20) / image.row_bytes(), 1, 1 << 16));
  const int batch = 2 * tbb::this_task_arena::max_concurrency();
  // The zlib header: deflate with a 32 KiB window, "fastest" level flag,
  // check bits making the pair a multiple of 31.
  std::vector<unsigned char> pending = {0x78, 0x01};
  uLong adler = 1;
  tbb::enumerable_thread_specific<std::unique_ptr<Deflater>> deflaters;
  std::vector<Chunk> chunks(static_cast<std::size_t>(batch));
  for (int y = 0; y < h;) {
    // A batch of chunks: those already finished, at least one, at most `batch`.
    const int first_end = std::min(h, y + rows_per_chunk);
    if (progress && !progress->wait_for(first_end))
      throw LocatedError(path.string() + ": error: the warp stopped");
    const int ready = progress ? std::min(h, progress->rows()) : h;
    std::size_t n = 0;
    for (int y0 = y; y0 < h && n < chunks.size(); y0 += rows_per_chunk) {
      const int y1 = std::min(h, y0 + rows_per_chunk);
      if (y1 > ready) break;
      chunks[n].y0 = y0;
      chunks[n].y1 = y1;
      chunks[n++].last = y1 == h;
    }
    // Isolated, so this thread does not pick up the warp's tasks meanwhile
    // (which may wait for the decoder) and stall the encoding.
    tbb::this_task_arena::isolate([&] {
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) {
        auto& d = deflaters.local();
        if (!d) d = std::make_unique<Deflater>(level);
        d->run(image, chunks[k]);
      });
    });
    for (std::size_t k = 0; k < n; ++k) {
      const Chunk& c = chunks[k];
      adler = adler32_combine(adler, c.adler, static_cast<z_off_t>(c.raw));
      pending.insert(pending.end(), c.deflated.data.get(), c.deflated.data.get() + c.deflated.size);
      if (c.last) put32(pending, static_cast<std::uint32_t>(adler));
      file.chunk("IDAT", pending.data(), pending.size());
      pending.clear();
      y = c.y1;
    }
  }
  file.chunk("IEND", nullptr, 0);
  file.close();
}

}  // namespace deflect::warp
