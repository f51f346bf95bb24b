#include "rall/core/embed.hpp"

#include <stdexcept>

#include "rall/core/nn/embedding.hpp"
#include "rall/core/nn/weights.hpp"

namespace rall::core {

namespace {

void check_input(const cv::Mat& image, const char* what) {
  if (image.empty()) throw std::invalid_argument(std::string(what) + " image is empty");
  if (image.type() != CV_8UC1) {
    throw std::invalid_argument(std::string(what) +
                                " image must be 8-bit single channel (got OpenCV type " +
                                std::to_string(image.type()) + ")");
  }
  if (image.rows % 16 != 0 || image.cols % 16 != 0) {
    throw std::invalid_argument(std::string(what) + " image is " + std::to_string(image.cols) +
                                " x " + std::to_string(image.rows) +
                                " px; both sides must be divisible by 16 (four pooling levels)");
  }
}

torch::Tensor to_input(const cv::Mat& image) {
  cv::Mat f;
  image.convertTo(f, CV_32F, 1.0 / 255.0);
  return torch::from_blob(f.data, {1, 1, f.rows, f.cols}, torch::kFloat32).clone();
}

cv::Mat to_image(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kCPU).contiguous().squeeze(0).squeeze(0);
  cv::Mat view(static_cast<int>(c.size(0)), static_cast<int>(c.size(1)), CV_32F, c.data_ptr());
  return view.clone();
}

}  // namespace

EmbedResult embed_images(const std::filesystem::path& weights, const cv::Mat& scan,
                         const cv::Mat& map, int threads) {
  check_input(scan, "scan");
  check_input(map, "map");
  if (threads < 1) throw std::invalid_argument("threads must be at least 1");
  torch::set_num_threads(threads);

  nn::EmbeddingNet net(true);
  nn::load_module_state(*net, read_safetensors(weights), weights.string(), "", {"patch_net."});
  net->eval();
  torch::NoGradGuard no_grad;
  const nn::EmbeddingOutputs out = net->forward(to_input(scan), to_input(map));
  return {to_image(out.mask), to_image(out.scan_masked), to_image(out.scan_feature),
          to_image(out.map_feature)};
}

}  // namespace rall::core
