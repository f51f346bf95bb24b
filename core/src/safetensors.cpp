#include "rall/core/safetensors.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rall/base/atomic_write.hpp"

namespace rall::core {

namespace {

std::size_t element_size(TensorDType dtype) {
  return dtype == TensorDType::kF32 ? 4 : 8;
}

TensorDType parse_dtype(const std::string& name, const std::string& where) {
  if (name == "F32") return TensorDType::kF32;
  if (name == "I64") return TensorDType::kI64;
  throw std::invalid_argument(where + ": unsupported dtype " + name + " (expected F32 or I64)");
}

const char* dtype_name(TensorDType dtype) {
  return dtype == TensorDType::kF32 ? "F32" : "I64";
}

uint64_t read_le64(const unsigned char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

int64_t TensorBlob::numel() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::string shape_string(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

SafetensorsFile read_safetensors(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(file + ": cannot open weights file");
  std::vector<unsigned char> data((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (data.size() < 8) throw std::invalid_argument(file + ": truncated (no safetensors header)");
  const uint64_t header_len = read_le64(data.data());
  if (header_len > data.size() - 8) {
    throw std::invalid_argument(file + ": header length " + std::to_string(header_len) +
                                " exceeds the file size " + std::to_string(data.size()) +
                                " (truncated or not a safetensors file)");
  }
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(data.begin() + 8,
                                   data.begin() + 8 + static_cast<std::ptrdiff_t>(header_len));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(file + ": header is not valid JSON: " + e.what());
  }
  if (!header.is_object()) throw std::invalid_argument(file + ": header is not a JSON object");
  const std::size_t base = 8 + header_len;
  const std::size_t payload = data.size() - base;

  SafetensorsFile result;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      for (const auto& [k, v] : entry.items()) {
        result.metadata[k] = v.is_string() ? v.get<std::string>() : v.dump();
      }
      continue;
    }
    const std::string where = file + ": tensor '" + name + "'";
    if (!entry.is_object() || !entry.contains("dtype") || !entry.contains("shape") ||
        !entry.contains("data_offsets")) {
      throw std::invalid_argument(where + ": needs dtype, shape and data_offsets");
    }
    TensorBlob blob;
    blob.dtype = parse_dtype(entry["dtype"].get<std::string>(), where);
    blob.shape = entry["shape"].get<std::vector<int64_t>>();
    const auto offsets = entry["data_offsets"].get<std::vector<uint64_t>>();
    if (offsets.size() != 2 || offsets[0] > offsets[1] || offsets[1] > payload) {
      throw std::invalid_argument(where + ": data_offsets outside the file's " +
                                  std::to_string(payload) + " data bytes (truncated file?)");
    }
    const uint64_t expected = static_cast<uint64_t>(blob.numel()) * element_size(blob.dtype);
    if (offsets[1] - offsets[0] != expected) {
      throw std::invalid_argument(where + ": " + std::to_string(offsets[1] - offsets[0]) +
                                  " bytes for shape " + shape_string(blob.shape) + ", expected " +
                                  std::to_string(expected));
    }
    blob.bytes.assign(data.begin() + static_cast<std::ptrdiff_t>(base + offsets[0]),
                      data.begin() + static_cast<std::ptrdiff_t>(base + offsets[1]));
    result.tensors.emplace(name, std::move(blob));
  }
  return result;
}

void write_safetensors(const std::filesystem::path& path, const SafetensorsFile& file) {
  nlohmann::json header = nlohmann::json::object();
  uint64_t offset = 0;
  for (const auto& [name, blob] : file.tensors) {
    const uint64_t size = blob.bytes.size();
    if (size != static_cast<uint64_t>(blob.numel()) * element_size(blob.dtype)) {
      throw std::invalid_argument("tensor '" + name + "' has " + std::to_string(size) +
                                  " bytes for shape " + shape_string(blob.shape));
    }
    header[name] = {{"dtype", dtype_name(blob.dtype)},
                    {"shape", blob.shape},
                    {"data_offsets", {offset, offset + size}}};
    offset += size;
  }
  if (!file.metadata.empty()) header["__metadata__"] = file.metadata;
  std::string text = header.dump();
  while ((8 + text.size()) % 8 != 0) text.push_back(' ');  // keep the data 8-byte aligned

  base::write_atomically(path, [&](std::ostream& out) {
    const uint64_t len = text.size();
    unsigned char le[8];
    for (int i = 0; i < 8; ++i) le[i] = static_cast<unsigned char>((len >> (8 * i)) & 0xFF);
    out.write(reinterpret_cast<const char*>(le), 8);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    for (const auto& [name, blob] : file.tensors) {
      out.write(reinterpret_cast<const char*>(blob.bytes.data()),
                static_cast<std::streamsize>(blob.bytes.size()));
    }
  });
}

}  // namespace rall::core
