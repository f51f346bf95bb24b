#include "rall/datasets/png_file.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "png_decode.hpp"
#include "rall/base/input_error.hpp"

namespace rall::datasets {
namespace {

constexpr std::array<uint8_t, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::size_t kChunkOverhead = 12;  // length, type, CRC

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  base::throw_input_error(path.string(), 0, what);
}

uint32_t read_be32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

std::vector<uint8_t> read_bytes(const std::filesystem::path& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the file (expected a PNG image)");
  std::vector<uint8_t> bytes;
  if (max_bytes == 0) {
    in.seekg(0, std::ios::end);
    bytes.resize(static_cast<std::size_t>(in.tellg()));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  } else {
    bytes.resize(max_bytes);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(max_bytes));
    bytes.resize(static_cast<std::size_t>(in.gcount()));
  }
  return bytes;
}

void check_signature_and_ihdr(const std::filesystem::path& path, const std::vector<uint8_t>& b) {
  if (b.size() < kSignature.size() ||
      !std::equal(kSignature.begin(), kSignature.end(), b.begin())) {
    fail(path, "not a PNG file (the 8-byte PNG signature is missing)");
  }
  const std::size_t ihdr_end = kSignature.size() + kChunkOverhead + 13;
  if (b.size() < ihdr_end) fail(path, "truncated PNG: the file ends inside the IHDR header");
  if (read_be32(&b[8]) != 13 || std::string(b.begin() + 12, b.begin() + 16) != "IHDR") {
    fail(path, "malformed PNG: the first chunk is not a 13-byte IHDR");
  }
}

PngHeader parse_ihdr(const std::vector<uint8_t>& b) {
  PngHeader header;
  header.width = static_cast<int>(read_be32(&b[16]));
  header.height = static_cast<int>(read_be32(&b[20]));
  header.bit_depth = b[24];
  header.color_type = b[25];
  return header;
}

// Walks the chunks: each must fit in the file, and the last must be IEND.
void check_chunks(const std::filesystem::path& path, const std::vector<uint8_t>& b) {
  std::size_t at = kSignature.size();
  while (true) {
    if (b.size() - at < kChunkOverhead) {
      fail(path, "truncated PNG: the file ends at byte " + std::to_string(b.size()) +
                     " before the IEND chunk");
    }
    const std::size_t length = read_be32(&b[at]);
    const std::string type(b.begin() + static_cast<std::ptrdiff_t>(at + 4),
                           b.begin() + static_cast<std::ptrdiff_t>(at + 8));
    if (length > b.size() - at - kChunkOverhead) {
      fail(path, "truncated PNG: chunk '" + type + "' at byte " + std::to_string(at) + " needs " +
                     std::to_string(length + kChunkOverhead) + " bytes but the file ends at byte " +
                     std::to_string(b.size()));
    }
    at += length + kChunkOverhead;
    if (type == "IEND") return;
  }
}

}  // namespace

PngHeader read_png_header(const std::filesystem::path& path) {
  const std::vector<uint8_t> bytes = read_bytes(path, kSignature.size() + kChunkOverhead + 13);
  check_signature_and_ihdr(path, bytes);
  return parse_ihdr(bytes);
}

cv::Mat read_png(const std::filesystem::path& path, PngDecoder decoder) {
  const std::vector<uint8_t> bytes = read_bytes(path, 0);
  check_signature_and_ihdr(path, bytes);
  check_chunks(path, bytes);
  if (decoder == PngDecoder::kLibdeflate)
    if (cv::Mat image = detail::decode_gray8_png(path, bytes); !image.empty()) return image;
  const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1,
                       const_cast<uint8_t*>(bytes.data()));
  cv::Mat image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  if (image.empty()) fail(path, "corrupt PNG: the image data cannot be decoded");
  return image;
}

}  // namespace rall::datasets
