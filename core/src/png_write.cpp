#include "rall/core/png_write.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "rall/base/atomic_write.hpp"

namespace rall::core {

void write_png_atomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<uint8_t> encoded;
  if (!cv::imencode(".png", image, encoded)) {
    throw std::runtime_error("cannot encode a PNG for " + path.string());
  }
  base::write_text_atomically(path, std::string(encoded.begin(), encoded.end()));
}

}  // namespace rall::core
