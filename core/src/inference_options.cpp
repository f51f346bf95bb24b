#include "rall/core/inference_options.hpp"

#include <fstream>
#include <stdexcept>

#include "rall/base/named_choices.hpp"

namespace rall::core {

namespace {

// The enum's value named `name`, or `fallback` for "auto"; throws naming the known values.
template <typename E>
E choice_from_name(const base::NamedChoices<E>& choices, const std::string& name, E fallback,
                   const char* what) {
  if (name == "auto") return fallback;
  if (const E* value = base::value_in(choices, name)) return *value;
  std::string known;
  for (const auto& [text, value] : choices) known += text + ", ";
  throw std::invalid_argument("unknown " + std::string(what) + " '" + name + "' (known: " + known +
                              "auto)");
}

}  // namespace

const base::NamedChoices<Precision>& precision_choices() {
  static const base::NamedChoices<Precision> table = {{"fp32", Precision::kFp32},
                                                      {"bf16", Precision::kBf16}};
  return table;
}

const base::NamedChoices<ConvKernel>& conv_kernel_choices() {
  static const base::NamedChoices<ConvKernel> table = {{"libtorch", ConvKernel::kLibTorch},
                                                       {"onednn", ConvKernel::kOneDnn},
                                                       {"onednn_int8", ConvKernel::kOneDnnInt8}};
  return table;
}

std::string precision_name(Precision precision) {
  return base::name_in(precision_choices(), precision);
}

Precision precision_from_name(const std::string& name) {
  return choice_from_name(precision_choices(), name, default_precision(), "precision");
}

std::string conv_kernel_name(ConvKernel kernel) {
  return base::name_in(conv_kernel_choices(), kernel);
}

ConvKernel conv_kernel_from_name(const std::string& name) {
  return choice_from_name(conv_kernel_choices(), name, default_conv_kernel(), "conv kernel");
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
