// safetensors and .npy headers (core/safetensors, core/npy).
#include "fuzz_input.hpp"
#include "rall/core/npy.hpp"
#include "rall/core/safetensors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const auto safetensors = rall::fuzz::write_input(data, size, ".safetensors");
  rall::fuzz::refused_is_fine([&] { rall::core::read_safetensors(safetensors); });
  const auto npy = rall::fuzz::write_input(data, size, ".npy");
  rall::fuzz::refused_is_fine([&] { rall::core::read_npy(npy); });
  return 0;
}
