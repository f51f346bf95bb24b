#include "rall/core/inference_options.hpp"

#include <fstream>
#include <stdexcept>

namespace rall::core {

std::string precision_name(Precision precision) {
  return precision == Precision::kBf16 ? "bf16" : "fp32";
}

Precision precision_from_name(const std::string& name) {
  if (name == "fp32") return Precision::kFp32;
  if (name == "bf16") return Precision::kBf16;
  if (name == "auto") return default_precision();
  throw std::invalid_argument("unknown precision '" + name + "' (known: fp32, bf16, auto)");
}

std::string conv_kernel_name(ConvKernel kernel) {
  return kernel == ConvKernel::kOneDnn ? "onednn" : "libtorch";
}

ConvKernel conv_kernel_from_name(const std::string& name) {
  if (name == "libtorch") return ConvKernel::kLibTorch;
  if (name == "onednn") return ConvKernel::kOneDnn;
  if (name == "auto") return default_conv_kernel();
  throw std::invalid_argument("unknown conv kernel '" + name + "' (known: libtorch, onednn, auto)");
}

ConvKernel default_conv_kernel() {
  return ConvKernel::kLibTorch;
}

bool cpu_has_native_bf16() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("flags", 0) != 0) continue;
    const auto has = [&](const char* flag) {
      return (" " + line + " ").find(std::string(" ") + flag + " ") != std::string::npos;
    };
    return has("avx512_bf16") || has("amx_bf16");
  }
  return false;
}

Precision default_precision() {
  static const bool native = cpu_has_native_bf16();
  return native ? Precision::kBf16 : Precision::kFp32;
}

InferenceOptions default_inference_options() {
  return {default_precision(), false, default_conv_kernel()};
}

InferenceOptions inference_options_from_names(const std::string& precision,
                                              const std::string& conv_kernel) {
  return {precision_from_name(precision), false, conv_kernel_from_name(conv_kernel)};
}

}  // namespace rall::core
