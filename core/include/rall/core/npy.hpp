#pragma once
// NumPy .npy files of float32 arrays (format 1.0, little-endian, C order): what `rall embed`
// writes and what the golden reference outputs are stored as.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace rall::core {

struct NpyArray {
  std::vector<int64_t> shape;
  std::vector<float> data;
};

// Throws std::runtime_error naming the file on a bad magic, an unsupported dtype ('<f4' only),
// Fortran order or a size that does not match the shape.
NpyArray read_npy(const std::filesystem::path& path);
void write_npy(const std::filesystem::path& path, const NpyArray& array);  // atomic

}  // namespace rall::core
