#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "rall/core/embed.hpp"
#include "rall/core/npy.hpp"

namespace rall::tools {

namespace {

cv::Mat read_gray8(const std::string& path, const char* what) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    throw std::invalid_argument(std::string(what) + " " + path +
                                ": cannot read image (missing, truncated or not an image)");
  }
  if (image.type() != CV_8UC1) {
    throw std::invalid_argument(std::string(what) + " " + path +
                                ": expected an 8-bit single-channel image, got " +
                                std::to_string(image.channels()) + " channel(s) of depth code " +
                                std::to_string(image.depth()));
  }
  return image;
}

void write_image_npy(const std::filesystem::path& path, const cv::Mat& image) {
  core::NpyArray array;
  array.shape = {image.rows, image.cols};
  array.data.assign(image.ptr<float>(), image.ptr<float>() + image.total());
  core::write_npy(path, array);
}

}  // namespace

int run_embed(const EmbedArgs& args) {
  const cv::Mat scan = read_gray8(args.scan, "scan");
  const cv::Mat map = read_gray8(args.map, "map");
  const core::EmbedResult out = core::embed_images(args.weights, scan, map, args.threads);
  const std::filesystem::path dir(args.out);
  write_image_npy(dir / "mask.npy", out.mask);
  write_image_npy(dir / "scan_masked.npy", out.scan_masked);
  write_image_npy(dir / "scan_feature.npy", out.scan_feature);
  write_image_npy(dir / "map_feature.npy", out.map_feature);
  std::cout << "rall embed: " << scan.cols << " x " << scan.rows << " scan, " << map.cols << " x "
            << map.rows << " map -> " << dir.string()
            << "/{mask,scan_masked,scan_feature,map_feature}.npy\n";
  return 0;
}

}  // namespace rall::tools
