#pragma once
// Moving module parameters and buffers to and from safetensors, strictly by name and shape.
#include <torch/torch.h>

#include <string>
#include <vector>

#include "rall/core/safetensors.hpp"

namespace rall::core::nn {

// Copies every parameter and buffer of `module` from `file`, prefixed by `prefix`. Throws
// std::runtime_error listing every missing tensor, every shape mismatch (tensor, file shape,
// model shape) and every file tensor under `prefix` the model does not have, except those under
// one of `ignored_prefixes`. `source` names the file in messages.
void load_module_state(torch::nn::Module& module, const SafetensorsFile& file,
                       const std::string& source, const std::string& prefix = "",
                       const std::vector<std::string>& ignored_prefixes = {});

// Adds every parameter and buffer of `module` to `file` under `prefix`.
void store_module_state(const torch::nn::Module& module, SafetensorsFile& file,
                        const std::string& prefix = "");

torch::Tensor to_tensor(const TensorBlob& blob);
TensorBlob to_blob(const torch::Tensor& tensor);

}  // namespace rall::core::nn
