#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "rall/core/npy.hpp"
#include "rall/core/safetensors.hpp"

using namespace rall::core;
namespace fs = std::filesystem;

namespace {

fs::path temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rall_test_st";
  fs::create_directories(dir);
  return dir / name;
}

TensorBlob f32(std::vector<int64_t> shape, float start) {
  TensorBlob b;
  b.shape = std::move(shape);
  std::vector<float> v(static_cast<std::size_t>(b.numel()));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = start + static_cast<float>(i);
  b.bytes.resize(v.size() * 4);
  std::memcpy(b.bytes.data(), v.data(), b.bytes.size());
  return b;
}

std::string error_of(const fs::path& p) {
  try {
    read_safetensors(p);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Safetensors, RoundTripKeepsNamesShapesBytesAndMetadata) {
  SafetensorsFile file;
  file.tensors["a.weight"] = f32({2, 3}, 1.0f);
  TensorBlob counter;
  counter.dtype = TensorDType::kI64;
  counter.shape = {};
  counter.bytes.assign(8, 0);
  counter.bytes[0] = 7;
  file.tensors["bn.num_batches_tracked"] = counter;
  file.metadata["config"] = "{\"x\": 1}";
  const fs::path path = temp("rt.safetensors");
  write_safetensors(path, file);
  const SafetensorsFile back = read_safetensors(path);
  ASSERT_EQ(back.tensors.size(), 2u);
  EXPECT_EQ(back.tensors.at("a.weight").shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(back.tensors.at("a.weight").bytes, file.tensors["a.weight"].bytes);
  EXPECT_EQ(back.tensors.at("bn.num_batches_tracked").dtype, TensorDType::kI64);
  EXPECT_EQ(back.tensors.at("bn.num_batches_tracked").numel(), 1);
  EXPECT_EQ(back.metadata.at("config"), "{\"x\": 1}");
}

TEST(Safetensors, TruncatedAndMalformedFilesAreRefusedByName) {
  SafetensorsFile file;
  file.tensors["w"] = f32({4, 4}, 0.0f);
  const fs::path good = temp("good.safetensors");
  write_safetensors(good, file);
  const auto size = fs::file_size(good);
  const fs::path cut = temp("cut.safetensors");
  fs::copy_file(good, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, size - 10);
  EXPECT_NE(error_of(cut).find("tensor 'w'"), std::string::npos) << error_of(cut);
  std::ofstream(temp("text.safetensors")) << "hello world, not weights";
  EXPECT_NE(error_of(temp("text.safetensors")).find("text.safetensors"), std::string::npos);
  std::ofstream(temp("tiny.safetensors")) << "abc";
  EXPECT_NE(error_of(temp("tiny.safetensors")).find("truncated"), std::string::npos);
  EXPECT_NE(error_of(temp("missing.safetensors")).find("cannot open"), std::string::npos);
}

TEST(Npy, RoundTripAndValidation) {
  NpyArray a;
  a.shape = {3, 2};
  a.data = {1, 2, 3, 4, 5, 6.5f};
  const fs::path path = temp("a.npy");
  write_npy(path, a);
  const NpyArray back = read_npy(path);
  EXPECT_EQ(back.shape, a.shape);
  EXPECT_EQ(back.data, a.data);
  std::ofstream(temp("bad.npy")) << "not numpy";
  EXPECT_THROW(read_npy(temp("bad.npy")), std::invalid_argument);
  a.data.pop_back();
  EXPECT_THROW(write_npy(path, a), std::invalid_argument);
}

// Found by fuzz_tensor_files: sizes declared in a header are checked against the file before
// anything is allocated (a 4 GB header length, a shape of 10^12 floats).
TEST(Npy, DeclaredSizesBeyondTheFileAreRefusedBeforeAllocating) {
  const std::string v2 = std::string("\x93NUMPY\x02\x00", 8) + std::string("\xff\xff\xff\x7f", 4);
  std::ofstream(temp("long_header.npy"), std::ios::binary) << v2 << "{'descr': '<f4'}";
  EXPECT_THROW(read_npy(temp("long_header.npy")), std::invalid_argument);
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (1000000, 1000000), }";
  header.resize(118, ' ');
  header += '\n';
  std::ofstream(temp("big_shape.npy"), std::ios::binary)
      << std::string("\x93NUMPY\x01\x00", 8) << static_cast<char>(header.size() & 0xff)
      << static_cast<char>(header.size() >> 8) << header << std::string(16, '\0');
  try {
    read_npy(temp("big_shape.npy"));
    ADD_FAILURE() << "a shape of 10^12 floats in a 150-byte file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs more floats"), std::string::npos) << e.what();
  }
  const std::string found = std::string(RALL_SOURCE_DIR) +
                            "/tests/fuzz/regressions/tensor_files/npy-header-length-oom.bin";
  EXPECT_THROW(read_npy(found), std::invalid_argument);
}
