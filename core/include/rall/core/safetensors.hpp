#pragma once
// safetensors files, read and written without LibTorch: an 8-byte little-endian header
// length, a JSON header {name: {"dtype", "shape", "data_offsets": [begin, end]}, "__metadata__":
// {string: string}}, then the raw little-endian tensor bytes. F32 and I64 are supported.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace rall::core {

enum class TensorDType { kF32, kI64 };

struct TensorBlob {
  TensorDType dtype = TensorDType::kF32;
  std::vector<int64_t> shape;
  std::vector<unsigned char> bytes;  // little-endian, row-major

  int64_t numel() const;
};

struct SafetensorsFile {
  std::map<std::string, TensorBlob> tensors;
  std::map<std::string, std::string> metadata;
};

// Throws std::runtime_error naming the file (and the tensor) on a truncated file, a bad header,
// an unsupported dtype or data offsets that do not match the shape.
SafetensorsFile read_safetensors(const std::filesystem::path& path);

// Atomic: written to "<path>.tmp" and renamed. Tensors are laid out in name order.
void write_safetensors(const std::filesystem::path& path, const SafetensorsFile& file);

std::string shape_string(const std::vector<int64_t>& shape);  // "[8, 1, 3, 3]"

}  // namespace rall::core
