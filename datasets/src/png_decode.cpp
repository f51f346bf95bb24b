#include "png_decode.hpp"

#include <libdeflate.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "rall/base/input_error.hpp"

namespace rall::datasets::detail {
namespace {

constexpr std::size_t kFirstChunk = 8;      // after the signature
constexpr std::size_t kChunkOverhead = 12;  // length, type, CRC

enum class RowFilter : uint8_t { kNone = 0, kSub = 1, kUp = 2, kAverage = 3, kPaeth = 4 };

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  base::throw_input_error(path.string(), 0, what);
}

uint32_t read_be32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

bool is_type(const uint8_t* chunk, const char* type) {
  return std::equal(type, type + 4, reinterpret_cast<const char*>(chunk + 4));
}

uint8_t paeth(int left, int up, int up_left) {
  const int p = left + up - up_left;
  const int pa = std::abs(p - left), pb = std::abs(p - up), pc = std::abs(p - up_left);
  if (pa <= pb && pa <= pc) return static_cast<uint8_t>(left);
  return static_cast<uint8_t>(pb <= pc ? up : up_left);
}

// One row of one-byte pixels: `in` is the filtered row, `up` the previous output row (zeros
// above the first row).
void unfilter_row(RowFilter filter, const uint8_t* in, const uint8_t* up, uint8_t* out, int n) {
  switch (filter) {
    case RowFilter::kNone:
      std::copy(in, in + n, out);
      return;
    case RowFilter::kSub: {
      uint8_t left = 0;
      for (int i = 0; i < n; ++i) out[i] = left = static_cast<uint8_t>(in[i] + left);
      return;
    }
    case RowFilter::kUp:
      for (int i = 0; i < n; ++i) out[i] = static_cast<uint8_t>(in[i] + up[i]);
      return;
    case RowFilter::kAverage: {
      int left = 0;
      for (int i = 0; i < n; ++i)
        out[i] = static_cast<uint8_t>(left = (in[i] + ((left + up[i]) >> 1)) & 0xff);
      return;
    }
    case RowFilter::kPaeth: {
      int left = 0, up_left = 0;
      for (int i = 0; i < n; ++i) {
        out[i] = static_cast<uint8_t>(in[i] + paeth(left, up[i], up_left));
        left = out[i];
        up_left = up[i];
      }
      return;
    }
  }
}

struct DecompressorDeleter {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

}  // namespace

cv::Mat decode_gray8_png(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  const uint8_t* ihdr = bytes.data() + kFirstChunk + 8;
  const int width = static_cast<int>(read_be32(ihdr)),
            height = static_cast<int>(read_be32(ihdr + 4));
  const bool gray8 = ihdr[8] == 8 && ihdr[9] == 0;
  const bool plain =
      ihdr[10] == 0 && ihdr[11] == 0 && ihdr[12] == 0;  // deflate, filter 0, no interlace
  if (!gray8 || !plain || width <= 0 || height <= 0 || width > (1 << 24) || height > (1 << 24))
    return {};

  // The IDAT payloads form one zlib stream; every critical chunk's CRC is checked as libpng does.
  std::vector<uint8_t> stream;
  for (std::size_t at = kFirstChunk;;) {
    const uint8_t* chunk = bytes.data() + at;
    const std::size_t length = read_be32(chunk);
    const bool critical = (chunk[4] & 0x20) == 0;
    if (critical) {
      const uint32_t crc = libdeflate_crc32(0, chunk + 4, length + 4);
      if (crc != read_be32(chunk + 8 + length))
        fail(path, "corrupt PNG: CRC mismatch in chunk '" +
                       std::string(reinterpret_cast<const char*>(chunk + 4), 4) + "' at byte " +
                       std::to_string(at));
    }
    if (is_type(chunk, "IDAT")) stream.insert(stream.end(), chunk + 8, chunk + 8 + length);
    if (is_type(chunk, "IEND")) break;
    at += length + kChunkOverhead;
  }

  const std::size_t stride = static_cast<std::size_t>(width) + 1;  // filter byte + pixels
  std::vector<uint8_t> filtered(stride * static_cast<std::size_t>(height));
  static thread_local std::unique_ptr<libdeflate_decompressor, DecompressorDeleter> inflater(
      libdeflate_alloc_decompressor());
  if (!inflater) throw std::bad_alloc();
  std::size_t produced = 0;
  const libdeflate_result result = libdeflate_zlib_decompress(
      inflater.get(), stream.data(), stream.size(), filtered.data(), filtered.size(), &produced);
  if (result != LIBDEFLATE_SUCCESS || produced != filtered.size())
    fail(path, "corrupt PNG: the image data does not inflate to " + std::to_string(height) +
                   " rows of " + std::to_string(stride) + " bytes");

  cv::Mat image(height, width, CV_8UC1);
  const std::vector<uint8_t> zeros(static_cast<std::size_t>(width), 0);
  for (int r = 0; r < height; ++r) {
    const uint8_t* in = filtered.data() + stride * static_cast<std::size_t>(r);
    if (in[0] > static_cast<uint8_t>(RowFilter::kPaeth))
      fail(path, "corrupt PNG: row " + std::to_string(r) + " has filter type " +
                     std::to_string(in[0]) + " (expected 0..4)");
    const uint8_t* up = r == 0 ? zeros.data() : image.ptr<uint8_t>(r - 1);
    unfilter_row(static_cast<RowFilter>(in[0]), in + 1, up, image.ptr<uint8_t>(r), width);
  }
  return image;
}

}  // namespace rall::datasets::detail
