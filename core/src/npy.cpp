#include "rall/core/npy.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <string>

#include "rall/base/atomic_write.hpp"

namespace rall::core {

NpyArray read_npy(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(file + ": cannot open .npy file");
  char magic[8];
  in.read(magic, 8);
  if (!in || std::memcmp(magic, "\x93NUMPY", 6) != 0) {
    throw std::invalid_argument(file + ": not a .npy file (bad magic)");
  }
  const int major = static_cast<unsigned char>(magic[6]);
  uint32_t header_len = 0;
  unsigned char len_bytes[4] = {0, 0, 0, 0};
  in.read(reinterpret_cast<char*>(len_bytes), major == 1 ? 2 : 4);
  header_len = len_bytes[0] | (len_bytes[1] << 8) | (len_bytes[2] << 16) |
               (static_cast<uint32_t>(len_bytes[3]) << 24);
  // Sizes come from the file: check them against its length before allocating anything.
  const std::uintmax_t file_size = std::filesystem::file_size(path);
  const std::uintmax_t prefix = 8 + (major == 1 ? 2 : 4);
  if (!in || header_len > file_size - std::min(file_size, prefix))
    throw std::invalid_argument(file + ": .npy header length " + std::to_string(header_len) +
                                " exceeds the file's " + std::to_string(file_size) + " bytes");
  std::string header(header_len, '\0');
  in.read(header.data(), header_len);
  if (!in) throw std::invalid_argument(file + ": truncated .npy header");

  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr':\\s*'([^']*)'")) || m[1] != "<f4") {
    throw std::invalid_argument(file + ": expected dtype '<f4' (float32), header: " + header);
  }
  if (std::regex_search(header, std::regex("'fortran_order':\\s*True"))) {
    throw std::invalid_argument(file + ": Fortran-ordered arrays are not supported");
  }
  if (!std::regex_search(header, m, std::regex("'shape':\\s*\\(([^)]*)\\)"))) {
    throw std::invalid_argument(file + ": no shape in the .npy header");
  }
  NpyArray array;
  const std::string dims = m[1];
  const std::regex number("\\d+");
  for (std::sregex_iterator it(dims.begin(), dims.end(), number), end; it != end; ++it)
    array.shape.push_back(std::stoll(it->str()));
  const std::uintmax_t available = (file_size - prefix - header_len) / 4;
  int64_t count = 1;
  for (int64_t d : array.shape) {
    if (d != 0 && static_cast<std::uintmax_t>(count) > available / static_cast<std::uintmax_t>(d))
      throw std::invalid_argument(file + ": shape (" + dims + ") needs more floats than the " +
                                  std::to_string(available) + " the file holds");
    count *= d;
  }
  array.data.resize(static_cast<std::size_t>(count));
  in.read(reinterpret_cast<char*>(array.data.data()), count * 4);
  if (in.gcount() != count * 4) {
    throw std::invalid_argument(file + ": holds fewer than the " + std::to_string(count) +
                                " floats its shape needs");
  }
  return array;
}

void write_npy(const std::filesystem::path& path, const NpyArray& array) {
  int64_t count = 1;
  std::string dims;
  for (int64_t d : array.shape) {
    count *= d;
    dims += std::to_string(d) + ", ";
  }
  if (array.shape.size() > 1) dims.erase(dims.size() - 2);  // "(3,)" keeps its comma
  if (static_cast<std::size_t>(count) != array.data.size()) {
    throw std::invalid_argument(path.string() + ": data size does not match the shape");
  }
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + dims + "), }";
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');

  base::write_atomically(path, [&](std::ostream& out) {
    out.write("\x93NUMPY\x01\x00", 8);
    const uint16_t len = static_cast<uint16_t>(header.size());
    const char len_bytes[2] = {static_cast<char>(len & 0xFF), static_cast<char>(len >> 8)};
    out.write(len_bytes, 2);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    out.write(reinterpret_cast<const char*>(array.data.data()), count * 4);
  });
}

}  // namespace rall::core
