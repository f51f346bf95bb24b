// The libdeflate PNG path against OpenCV's decoder (the kept reference): every filter type,
// split image data, the real RobotCar scans, and the errors of damaged files.
#include <gtest/gtest.h>

#include <libdeflate.h>

#include <array>
#include <random>

#include "radar_fixtures.hpp"
#include "rall/base/input_error.hpp"
#include "rall/core/png_write.hpp"
#include "rall/datasets/png_file.hpp"
#include "shared_data.hpp"

namespace {

using namespace rall::datasets;
using rall::base::InputError;

void put_be32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

void put_chunk(std::vector<uint8_t>& out, const char* type, const std::vector<uint8_t>& data) {
  put_be32(out, static_cast<uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put_be32(out, libdeflate_crc32(0, out.data() + start, out.size() - start));
}

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

// The PNG bytes of an 8-bit gray image, row r filtered with filters[r % size], the zlib stream
// cut into `idat_chunks` IDAT chunks.
std::vector<uint8_t> encode_gray8(const cv::Mat& image, const std::vector<int>& filters,
                                  int idat_chunks = 1) {
  std::vector<uint8_t> raw;
  for (int r = 0; r < image.rows; ++r) {
    const int filter = filters[static_cast<std::size_t>(r) % filters.size()];
    raw.push_back(static_cast<uint8_t>(filter));
    for (int c = 0; c < image.cols; ++c) {
      const int x = image.at<uint8_t>(r, c), a = c ? image.at<uint8_t>(r, c - 1) : 0,
                b = r ? image.at<uint8_t>(r - 1, c) : 0,
                cc = r && c ? image.at<uint8_t>(r - 1, c - 1) : 0;
      const std::array<int, 5> predicted = {0, a, b, (a + b) / 2, paeth(a, b, cc)};
      raw.push_back(static_cast<uint8_t>(x - predicted[static_cast<std::size_t>(filter)]));
    }
  }
  libdeflate_compressor* compressor = libdeflate_alloc_compressor(6);
  std::vector<uint8_t> stream(libdeflate_zlib_compress_bound(compressor, raw.size()));
  stream.resize(
      libdeflate_zlib_compress(compressor, raw.data(), raw.size(), stream.data(), stream.size()));
  libdeflate_free_compressor(compressor);

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<uint8_t> ihdr;
  put_be32(ihdr, static_cast<uint32_t>(image.cols));
  put_be32(ihdr, static_cast<uint32_t>(image.rows));
  ihdr.insert(ihdr.end(), {8, 0, 0, 0, 0});
  put_chunk(png, "IHDR", ihdr);
  put_chunk(png, "tEXt", {'k', 0, 'v'});
  const std::size_t piece = stream.size() / static_cast<std::size_t>(idat_chunks) + 1;
  for (std::size_t at = 0; at < stream.size(); at += piece)
    put_chunk(png, "IDAT",
              {stream.begin() + static_cast<std::ptrdiff_t>(at),
               stream.begin() + static_cast<std::ptrdiff_t>(std::min(stream.size(), at + piece))});
  put_chunk(png, "IEND", {});
  return png;
}

cv::Mat random_gray(int rows, int cols, unsigned seed) {
  cv::Mat image(rows, cols, CV_8UC1);
  std::mt19937 rng(seed);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)  // smooth ramps plus noise, so every predictor is exercised
      image.at<uint8_t>(r, c) = static_cast<uint8_t>((r * 7 + c * 3 + rng() % 40) & 0xff);
  return image;
}

void write_bytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

std::string error_of(const std::filesystem::path& path) {
  try {
    read_png(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PngDecode, EveryFilterTypeMatchesTheImageAndOpenCv) {
  rall::test::ScratchDir dir;
  for (const auto& [rows, cols, chunks] : {std::array{9, 23, 1}, {5, 1, 1}, {40, 301, 4}}) {
    const cv::Mat image = random_gray(rows, cols, static_cast<unsigned>(rows * cols));
    const auto path = dir / ("f" + std::to_string(cols) + ".png");
    write_bytes(path, encode_gray8(image, {0, 1, 2, 3, 4, 4, 3, 2, 1}, chunks));
    EXPECT_TRUE(same(read_png(path), image)) << cols << " columns";
    EXPECT_TRUE(same(read_png(path, PngDecoder::kOpenCv), image)) << cols << " columns";
  }
}

TEST(PngDecode, RealRobotCarScansDecodeLikeOpenCv) {
  RALL_REQUIRE_SHARED_DATA(sample, "robotcar-sample");
  int scans = 0;
  for (const auto& entry : std::filesystem::directory_iterator(sample / "radar")) {
    if (entry.path().extension() != ".png") continue;
    EXPECT_TRUE(same(read_png(entry.path()), read_png(entry.path(), PngDecoder::kOpenCv)))
        << entry.path();
    ++scans;
  }
  EXPECT_EQ(scans, 11);
}

TEST(PngDecode, OtherPngKindsGoThroughOpenCv) {
  rall::test::ScratchDir dir;
  cv::Mat gray16(7, 5, CV_16UC1), color(6, 4, CV_8UC3);
  cv::randu(gray16, 0, 65535);
  cv::randu(color, 0, 255);
  for (const cv::Mat& image : {gray16, color}) {
    const auto path = dir / "other.png";
    rall::core::write_png_atomically(path, image);
    EXPECT_TRUE(same(read_png(path), image));
  }
}

TEST(PngDecode, DamagedImageDataIsRefusedWithItsCause) {
  rall::test::ScratchDir dir;
  const std::vector<uint8_t> good = encode_gray8(random_gray(12, 30, 3), {1, 4});
  const std::size_t idat = 8 + 25 + 15;  // signature, IHDR chunk, tEXt chunk

  std::vector<uint8_t> crc = good;
  crc[idat + 10] ^= 0x40;
  write_bytes(dir / "crc.png", crc);
  EXPECT_NE(error_of(dir / "crc.png").find("CRC mismatch in chunk 'IDAT'"), std::string::npos)
      << error_of(dir / "crc.png");
  EXPECT_NE(error_of(dir / "crc.png").find("crc.png"), std::string::npos);

  // A bad filter byte with a correct CRC: the stream inflates but row 0 cannot be unfiltered.
  cv::Mat image = random_gray(3, 4, 1);
  std::vector<uint8_t> filter = encode_gray8(image, {7});
  write_bytes(dir / "filter.png", filter);
  EXPECT_NE(error_of(dir / "filter.png").find("row 0 has filter type 7"), std::string::npos)
      << error_of(dir / "filter.png");

  // An image declared taller than its data.
  std::vector<uint8_t> tall = good;
  tall[8 + 8 + 7] = 13;  // height 12 -> 13; the IHDR CRC is fixed up below
  const uint32_t ihdr_crc = libdeflate_crc32(0, tall.data() + 12, 17);
  for (int k = 0; k < 4; ++k) tall[29 + k] = static_cast<uint8_t>(ihdr_crc >> (24 - 8 * k));
  write_bytes(dir / "tall.png", tall);
  EXPECT_NE(error_of(dir / "tall.png").find("does not inflate to 13 rows of 31 bytes"),
            std::string::npos)
      << error_of(dir / "tall.png");
}

}  // namespace
