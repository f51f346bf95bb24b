#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "rall/base/input_error.hpp"
#include "rall/core/map_info.hpp"

namespace rall::core {
namespace {
namespace fs = std::filesystem;

class MapJson : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rall_core_map_json_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  // Expects read_map_json to throw an InputError whose message names the file and
  // contains every given fragment.
  void expect_error(const fs::path& path, std::initializer_list<const char*> fragments) {
    try {
      read_map_json(path);
      ADD_FAILURE() << "no exception for " << path;
    } catch (const rall::base::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path.string()), std::string::npos) << what;
      for (const char* f : fragments) EXPECT_NE(what.find(f), std::string::npos) << what;
    }
  }

  fs::path dir_;
};

TEST_F(MapJson, RoundTrip) {
  MapInfo info;
  info.image = dir_ / "maps" / "oxford_laser_map.png";
  info.res_m = 0.25;
  info.convention_abcd = {-800, 1200, -500, 1500};
  const fs::path json_path = dir_ / "oxford.json";
  write_map_json(json_path, info);
  EXPECT_FALSE(fs::exists(json_path.string() + ".tmp"));

  // The image is stored relative to the json's folder.
  std::ifstream in(json_path);
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc.at("image").get<std::string>(), "maps/oxford_laser_map.png");
  EXPECT_EQ(doc.size(), 3u);

  const MapInfo back = read_map_json(json_path);
  EXPECT_EQ(fs::weakly_canonical(back.image), fs::weakly_canonical(info.image));
  EXPECT_EQ(back.res_m, 0.25);
  EXPECT_EQ(back.convention_abcd, info.convention_abcd);
  EXPECT_EQ(back.width_px, 0);

  // Overwriting an existing file works (rename replaces it).
  info.res_m = 0.5;
  write_map_json(json_path, info);
  EXPECT_EQ(read_map_json(json_path).res_m, 0.5);
}

TEST_F(MapJson, ImageRelativeToJsonFolder) {
  const fs::path p = write(
      "m.json", R"({"image": "x.png", "res_m": 0.25, "convention_abcd": [-200, 600, -200, 600]})");
  EXPECT_EQ(read_map_json(p).image, dir_ / "x.png");
}

TEST_F(MapJson, MissingFile) {
  expect_error(dir_ / "nope.json", {"cannot open"});
}

TEST_F(MapJson, NotJson) {
  expect_error(write("bad.json", "{\"image\": "), {"not valid JSON"});
}

TEST_F(MapJson, NotAnObject) {
  expect_error(write("arr.json", "[1, 2]"), {"object"});
}

TEST_F(MapJson, MissingKeys) {
  expect_error(write("a.json", R"({"res_m": 0.25, "convention_abcd": [0, 0, 0, 0]})"),
               {"missing", "'image'"});
  expect_error(write("b.json", R"({"image": "x.png", "convention_abcd": [0, 0, 0, 0]})"),
               {"missing", "'res_m'"});
  expect_error(write("c.json", R"({"image": "x.png", "res_m": 0.25})"),
               {"missing", "'convention_abcd'"});
}

TEST_F(MapJson, UnknownKey) {
  expect_error(write("u.json", R"({"image": "x.png", "res_m": 0.25,
                                   "convention_abcd": [0, 0, 0, 0], "resolution": 1})"),
               {"unknown key", "'resolution'"});
}

TEST_F(MapJson, WrongTypes) {
  expect_error(write("t1.json", R"({"image": 5, "res_m": 0.25, "convention_abcd": [0, 0, 0, 0]})"),
               {"'image'", "string"});
  expect_error(write("t2.json", R"({"image": "", "res_m": 0.25, "convention_abcd": [0, 0, 0, 0]})"),
               {"'image'", "non-empty"});
  expect_error(
      write("t3.json", R"({"image": "x.png", "res_m": "0.25", "convention_abcd": [0, 0, 0, 0]})"),
      {"'res_m'", "number"});
  expect_error(
      write("t4.json", R"({"image": "x.png", "res_m": true, "convention_abcd": [0, 0, 0, 0]})"),
      {"'res_m'", "number"});
  expect_error(
      write("t5.json", R"({"image": "x.png", "res_m": 0.25, "convention_abcd": [0, 0, 0]})"),
      {"'convention_abcd'", "4 numbers"});
  expect_error(
      write("t6.json", R"({"image": "x.png", "res_m": 0.25, "convention_abcd": [0, "0", 0, 0]})"),
      {"'convention_abcd'", "4 numbers"});
  expect_error(write("t7.json", R"({"image": "x.png", "res_m": 0.25, "convention_abcd": 4})"),
               {"'convention_abcd'", "4 numbers"});
}

TEST_F(MapJson, BadValues) {
  expect_error(
      write("v1.json", R"({"image": "x.png", "res_m": 0, "convention_abcd": [0, 0, 0, 0]})"),
      {"'res_m'", "> 0"});
  expect_error(
      write("v2.json", R"({"image": "x.png", "res_m": -0.25, "convention_abcd": [0, 0, 0, 0]})"),
      {"'res_m'", "> 0"});
  expect_error(
      write("v3.json", R"({"image": "x.png", "res_m": 0.25, "convention_abcd": [0.1, 0, 0, 0]})"),
      {"'convention_abcd'", "whole multiple"});
}

TEST_F(MapJson, WriteRejectsBadInfo) {
  MapInfo info;
  info.image = dir_ / "x.png";
  info.res_m = -1.0;
  EXPECT_THROW(write_map_json(dir_ / "w.json", info), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir_ / "w.json"));
  EXPECT_FALSE(fs::exists(dir_ / "w.json.tmp"));
}

}  // namespace
}  // namespace rall::core
