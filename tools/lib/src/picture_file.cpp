#include "rall/tools/picture_file.hpp"

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "rall/base/atomic_write.hpp"

namespace rall::tools {

void write_picture_png(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<uint8_t> encoded;
  if (!cv::imencode(".png", image, encoded, {cv::IMWRITE_PNG_COMPRESSION, 9}))
    throw std::runtime_error("cannot encode a PNG for " + path.string());
  base::write_text_atomically(path, std::string(encoded.begin(), encoded.end()));
}

}  // namespace rall::tools
