#pragma once
// How the measurement model runs at inference (tracking, search, tables); training is always
// fp32. None of this changes the model file.
#include <string>

#include "rall/base/named_choices.hpp"

namespace rall::core {

enum class Precision {
  kFp32,  // the reference arithmetic
  kBf16,  // weights, activations and the difference tensor in bfloat16 through oneDNN (AMX or
          // AVX512_BF16 where the CPU has them); the cost volume's warp and the distribution
          // stay fp32. Accuracy cost: results/bench/bf16_accuracy.json.
};

// Which kernels run the U-Nets' convolutions (bench: BM_ConvLayer, BM_UNet, results/bench/).
enum class ConvKernel {
  kLibTorch,  // torch::nn modules (oneDNN behind them, with a reorder around every convolution)
  kOneDnn,    // oneDNN's primitives directly, blocked layout throughout (nn/onednn_unet.hpp);
              // where oneDNN cannot build them, the LibTorch path runs instead
  kOneDnnInt8,  // kOneDnn, and the patch network's first layer in int8 (nn/onednn_int8_patch.hpp;
                // VNNI); the rest of the patch network at the precision
};

struct InferenceOptions {
  Precision precision = Precision::kFp32;
  // Scan branch (mask + radar U-Nets) and map branch (lidar U-Net) on two threads of one
  // OpenMP thread each, instead of one after the other on all threads.
  bool concurrent_branches = false;
  ConvKernel conv_kernel = ConvKernel::kLibTorch;
};

// The names of the CLI and the reports, one table per enum ("auto" is the CLI's, not a value).
const base::NamedChoices<Precision>& precision_choices();
const base::NamedChoices<ConvKernel>& conv_kernel_choices();
std::string precision_name(Precision precision);
std::string conv_kernel_name(ConvKernel kernel);
// "libtorch" | "onednn" | "auto" (default_conv_kernel()); throws std::invalid_argument naming
// the known values otherwise.
ConvKernel conv_kernel_from_name(const std::string& name);
// The U-Net kernel `auto` picks (results/bench/conv_layers.md, measurement_model_levers.md).
ConvKernel default_conv_kernel();
// "fp32" | "bf16" | "auto" (default_precision()); throws std::invalid_argument naming the
// known values otherwise.
Precision precision_from_name(const std::string& name);
// Whether this CPU has native bfloat16 dot products (AVX512_BF16 or AMX-BF16, from
// /proc/cpuinfo). Without them oneDNN falls back to slow reference kernels.
bool cpu_has_native_bf16();
// bf16 where the CPU has native bf16, else fp32. bf16 costs at most 1.1 % of simulated
// tracking ATE and 0.02 m / 0.02 deg on the real-radar table (results/bench/README.md) for
// 2.5-3x the speed; without native support it would be slower than fp32.
Precision default_precision();
// What `rall track`, `demo`, `search` and `table real` run when not told otherwise:
// default_precision(), branches one after the other (concurrent ones were slower, same file).
InferenceOptions default_inference_options();
// The CLI's --precision and --conv-kernel names (each with "auto"), sequential branches.
InferenceOptions inference_options_from_names(const std::string& precision,
                                              const std::string& conv_kernel);

}  // namespace rall::core
