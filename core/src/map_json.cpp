#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "rall/core/map_info.hpp"

namespace rall::core {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kImageKey = "image";
constexpr const char* kResKey = "res_m";
constexpr const char* kAbcdKey = "convention_abcd";

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw std::runtime_error("map json " + path.string() + ": " + what);
}

const json& require(const fs::path& path, const json& doc, const char* key, const char* expected) {
  const auto it = doc.find(key);
  if (it == doc.end()) fail(path, std::string("missing key \"") + key + "\" (" + expected + ")");
  return *it;
}

bool is_plain_number(const json& v) {
  return v.is_number() && !v.is_boolean();
}

// Both directions check the same things, so a written file always reads back.
void check_values(const fs::path& path, double res_m, const std::array<double, 4>& abcd) {
  if (!std::isfinite(res_m) || res_m <= 0.0) {
    fail(path, std::string("key \"") + kResKey + "\" must be a finite number > 0, got " +
                   std::to_string(res_m));
  }
  for (double v : abcd) {
    if (!std::isfinite(v)) {
      fail(path, std::string("key \"") + kAbcdKey + "\" must hold finite numbers");
    }
  }
  for (int i : {0, 3}) {
    const double px = abcd[i] / res_m;
    if (std::abs(px - std::round(px)) > 1e-6) {
      fail(path, std::string("key \"") + kAbcdKey + "\": " + (i == 0 ? "a" : "d") +
                     " must be a whole multiple of res_m (got " + std::to_string(px) + " pixels)");
    }
  }
}

}  // namespace

MapInfo read_map_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::parse_error& e) {
    fail(path, std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) fail(path, "expected a JSON object at the top level");
  for (const auto& item : doc.items()) {
    const std::string& key = item.key();
    if (key != kImageKey && key != kResKey && key != kAbcdKey) {
      fail(path, "unknown key \"" + key + "\" (expected image, res_m, convention_abcd)");
    }
  }

  const json& image = require(path, doc, kImageKey, "a non-empty string, the PNG path");
  if (!image.is_string() || image.get<std::string>().empty()) {
    fail(path,
         std::string("key \"") + kImageKey + "\" must be a non-empty string, got " + image.dump());
  }
  const json& res = require(path, doc, kResKey, "a number > 0, metres per pixel");
  if (!is_plain_number(res)) {
    fail(path, std::string("key \"") + kResKey + "\" must be a number, got " + res.dump());
  }
  const json& abcd = require(path, doc, kAbcdKey, "an array of 4 numbers [a, b, c, d]");
  if (!abcd.is_array() || abcd.size() != 4) {
    fail(path,
         std::string("key \"") + kAbcdKey + "\" must be an array of 4 numbers, got " + abcd.dump());
  }

  MapInfo info;
  info.image = path.parent_path() / fs::path(image.get<std::string>());
  info.res_m = res.get<double>();
  for (std::size_t i = 0; i < 4; ++i) {
    if (!is_plain_number(abcd[i])) {
      fail(path, std::string("key \"") + kAbcdKey + "\" must be an array of 4 numbers, got " +
                     abcd.dump());
    }
    info.convention_abcd[i] = abcd[i].get<double>();
  }
  check_values(path, info.res_m, info.convention_abcd);
  return info;
}

void write_map_json(const fs::path& path, const MapInfo& info) {
  check_values(path, info.res_m, info.convention_abcd);
  if (info.image.empty()) fail(path, std::string("key \"") + kImageKey + "\" is empty");

  const fs::path dir = fs::absolute(path).parent_path().lexically_normal();
  const fs::path image = fs::absolute(info.image).lexically_normal().lexically_proximate(dir);
  json doc;
  doc[kImageKey] = image.generic_string();
  doc[kResKey] = info.res_m;
  doc[kAbcdKey] = info.convention_abcd;

  const fs::path tmp = fs::path(path.string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) fail(path, "cannot write " + tmp.string());
    out << doc.dump(2) << '\n';
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      fail(path, "failed writing " + tmp.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    fail(path, "cannot rename " + tmp.string() + " into place: " + ec.message());
  }
}

}  // namespace rall::core
