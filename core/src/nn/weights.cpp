#include "rall/core/nn/weights.hpp"

#include <cstring>
#include <set>
#include <stdexcept>

namespace rall::core::nn {

namespace {

std::vector<int64_t> sizes_of(const torch::Tensor& t) {
  return std::vector<int64_t>(t.sizes().begin(), t.sizes().end());
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

torch::Tensor to_tensor(const TensorBlob& blob) {
  const auto dtype = blob.dtype == TensorDType::kF32 ? torch::kFloat32 : torch::kInt64;
  torch::Tensor t = torch::empty(blob.shape, torch::TensorOptions().dtype(dtype));
  std::memcpy(t.data_ptr(), blob.bytes.data(), blob.bytes.size());
  return t;
}

TensorBlob to_blob(const torch::Tensor& tensor) {
  const torch::Tensor t = tensor.detach().to(torch::kCPU).contiguous();
  TensorBlob blob;
  if (t.scalar_type() == torch::kFloat32) {
    blob.dtype = TensorDType::kF32;
  } else if (t.scalar_type() == torch::kInt64) {
    blob.dtype = TensorDType::kI64;
  } else {
    throw std::invalid_argument("only float32 and int64 tensors can be stored");
  }
  blob.shape = sizes_of(t);
  blob.bytes.resize(static_cast<std::size_t>(t.numel() * t.element_size()));
  std::memcpy(blob.bytes.data(), t.data_ptr(), blob.bytes.size());
  return blob;
}

void load_module_state(torch::nn::Module& module, const SafetensorsFile& file,
                       const std::string& source, const std::string& prefix,
                       const std::vector<std::string>& ignored_prefixes) {
  std::vector<std::pair<std::string, torch::Tensor>> targets;
  for (auto& item : module.named_parameters(true)) targets.emplace_back(item.key(), item.value());
  for (auto& item : module.named_buffers(true)) targets.emplace_back(item.key(), item.value());

  std::string problems;
  std::set<std::string> used;
  for (auto& [name, target] : targets) {
    const std::string key = prefix + name;
    const auto it = file.tensors.find(key);
    if (it == file.tensors.end()) {
      problems +=
          "\n  missing tensor " + key + " (model shape " + shape_string(sizes_of(target)) + ")";
      continue;
    }
    used.insert(key);
    if (it->second.shape != sizes_of(target)) {
      problems += "\n  tensor " + key + " has shape " + shape_string(it->second.shape) +
                  " in the file, the model expects " + shape_string(sizes_of(target));
      continue;
    }
    torch::NoGradGuard no_grad;
    target.copy_(to_tensor(it->second).to(target.scalar_type()));
  }
  for (const auto& [key, blob] : file.tensors) {
    if (!starts_with(key, prefix) || used.count(key)) continue;
    bool ignored = false;
    for (const std::string& p : ignored_prefixes) ignored = ignored || starts_with(key, p);
    if (!ignored) problems += "\n  unexpected tensor " + key + " " + shape_string(blob.shape);
  }
  if (!problems.empty()) {
    throw std::invalid_argument(source + ": weights do not match the model:" + problems);
  }
}

void store_module_state(const torch::nn::Module& module, SafetensorsFile& file,
                        const std::string& prefix) {
  for (const auto& item : module.named_parameters(true))
    file.tensors[prefix + item.key()] = to_blob(item.value());
  for (const auto& item : module.named_buffers(true))
    file.tensors[prefix + item.key()] = to_blob(item.value());
}

}  // namespace rall::core::nn
