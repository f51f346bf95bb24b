#pragma once
// Shared by the fuzz targets: the readers take paths, so each input is written to one scratch
// file per process first. A reader may refuse an input with any std::exception (that is its
// job); a crash, a hang or a sanitizer report is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace rall::fuzz {

inline std::filesystem::path scratch_file(const std::string& suffix) {
  return std::filesystem::temp_directory_path() /
         ("rall_fuzz_" + std::to_string(::getpid()) + suffix);
}

inline std::filesystem::path write_input(const uint8_t* data, std::size_t size,
                                         const std::string& suffix) {
  const std::filesystem::path path = scratch_file(suffix);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

template <typename F>
void refused_is_fine(F&& read) {
  try {
    read();
  } catch (const std::exception&) {
  }
}

}  // namespace rall::fuzz
