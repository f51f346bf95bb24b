#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/base/json_reader.hpp"
#include "rall/core/map_info.hpp"

namespace rall::core {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kImageKey = "image";
constexpr const char* kResKey = "res_m";
constexpr const char* kAbcdKey = "convention_abcd";

[[noreturn]] void fail(const fs::path& path, const std::string& key, const std::string& what) {
  base::throw_input_error(path.string(), 0, "key '" + key + "': " + what);
}

// Both directions check the same things, so a written file always reads back.
void check_values(const fs::path& path, double res_m, const std::array<double, 4>& abcd) {
  if (!std::isfinite(res_m) || res_m <= 0.0)
    fail(path, kResKey, "must be a finite number > 0, got " + std::to_string(res_m));
  for (double v : abcd)
    if (!std::isfinite(v)) fail(path, kAbcdKey, "must hold finite numbers");
  for (int i : {0, 3}) {
    const double px = abcd[i] / res_m;
    if (std::abs(px - std::round(px)) > 1e-6)
      fail(path, kAbcdKey,
           std::string(i == 0 ? "a" : "d") + " must be a whole multiple of res_m (got " +
               std::to_string(px) + " pixels)");
  }
}

}  // namespace

MapInfo read_map_json(const fs::path& path) {
  const json doc = base::read_json_file(path);
  base::JsonObjectReader r(doc, path.string());
  constexpr base::Presence kRequired = base::Presence::kRequired;
  std::string image;
  r.read(kImageKey, image, kRequired);
  if (image.empty()) r.fail(kImageKey, "must be a non-empty string (the PNG path)");
  MapInfo info;
  info.image = path.parent_path() / fs::path(image);
  r.read(kResKey, info.res_m, kRequired);
  std::vector<double> abcd;
  r.read_numbers(kAbcdKey, 4, abcd, kRequired);
  std::copy(abcd.begin(), abcd.end(), info.convention_abcd.begin());
  r.reject_unknown();
  check_values(path, info.res_m, info.convention_abcd);
  return info;
}

void write_map_json(const fs::path& path, const MapInfo& info) {
  check_values(path, info.res_m, info.convention_abcd);
  if (info.image.empty()) fail(path, kImageKey, "is empty");

  const fs::path dir = fs::absolute(path).parent_path().lexically_normal();
  const fs::path image = fs::absolute(info.image).lexically_normal().lexically_proximate(dir);
  json doc;
  doc[kImageKey] = image.generic_string();
  doc[kResKey] = info.res_m;
  doc[kAbcdKey] = info.convention_abcd;
  base::write_text_atomically(path, doc.dump(2) + "\n");
}

}  // namespace rall::core
