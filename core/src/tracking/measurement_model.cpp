#include "rall/core/tracking/measurement_model.hpp"

#include <torch/torch.h>

#include <stdexcept>

#include "rall/core/nn/inference_net.hpp"

namespace rall::core {

namespace {

torch::Tensor image_tensor(const cv::Mat& m, int size, const char* what) {
  if (m.type() != CV_32FC1 || m.rows != size || m.cols != size || !m.isContinuous())
    throw std::invalid_argument(std::string("measurement: the ") + what + " must be CV_32F " +
                                std::to_string(size) + " x " + std::to_string(size) + ", got " +
                                std::to_string(m.cols) + " x " + std::to_string(m.rows));
  return torch::from_blob(const_cast<float*>(m.ptr<float>()), {1, 1, size, size}, torch::kFloat32)
      .clone();
}

OffsetMeasurement to_measurement(const nn::OffsetDistribution& d,
                                 const torch::Tensor& per_candidate_mad, const ModelConfig& config,
                                 const Pose2& at) {
  const torch::Tensor mean = d.mean[0].to(torch::kFloat64).contiguous();
  const torch::Tensor var = d.variance[0].to(torch::kFloat64).contiguous();
  OffsetMeasurement m;
  m.mean = {mean[0].item<double>(), mean[1].item<double>(), mean[2].item<double>()};
  m.variance = {var[0].item<double>(), var[1].item<double>(), var[2].item<double>()};
  const torch::Tensor p = d.log_volume[0].exp().contiguous().to(torch::kFloat32).flatten();
  m.volume.at = at;
  m.volume.probability.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
  m.volume.steps = config.offset_steps;
  m.volume.range_m = config.offset_range_m;
  m.volume.range_rad = config.offset_range_deg * M_PI / 180.0;
  if (per_candidate_mad.defined()) {
    const int64_t best = d.log_volume[0].flatten().argmax().item<int64_t>();
    m.embedding_distance =
        (per_candidate_mad[0][best] / (per_candidate_mad[0].mean() + 1e-12)).item<double>();
  }
  return m;
}

double zncc(const torch::Tensor& a, const torch::Tensor& b) {
  const torch::Tensor x = a.flatten() - a.mean(), y = b.flatten() - b.mean();
  return (x.dot(y) / (x.norm() * y.norm() + 1e-12)).item<double>();
}

void check_crops(const std::vector<cv::Mat>& crops, const std::vector<Pose2>& at) {
  if (crops.size() != at.size())
    throw std::invalid_argument("measurement: " + std::to_string(crops.size()) + " crops but " +
                                std::to_string(at.size()) + " poses");
}

class NetworkMeasurement : public MeasurementModel {
 public:
  explicit NetworkMeasurement(nn::InferenceNet net) : net_(std::move(net)) {}
  OffsetMeasurement measure(const cv::Mat& scan, const cv::Mat& map_crop, const Pose2& at,
                            bool with_embedding_distance) override {
    torch::NoGradGuard no_grad;
    const int s = net_.config().image_px;
    const auto [scan_feature, map_feature] =
        net_.embed(image_tensor(scan, s, "scan"), image_tensor(map_crop, s, "map crop"));
    return measure_features(scan_feature, map_feature, at, with_embedding_distance);
  }
  std::vector<OffsetMeasurement> measure_crops(const cv::Mat& scan,
                                               const std::vector<cv::Mat>& crops,
                                               const std::vector<Pose2>& at,
                                               bool with_embedding_distance) override {
    check_crops(crops, at);
    torch::NoGradGuard no_grad;
    const int s = net_.config().image_px;
    const torch::Tensor scan_feature = net_.embed_scan(image_tensor(scan, s, "scan"));
    std::vector<OffsetMeasurement> out;
    for (std::size_t i = 0; i < crops.size(); ++i)
      out.push_back(measure_features(scan_feature,
                                     net_.embed_map(image_tensor(crops[i], s, "map crop")), at[i],
                                     with_embedding_distance));
    return out;
  }
  double embedding_correlation(const cv::Mat& scan, const cv::Mat& map_crop) override {
    torch::NoGradGuard no_grad;
    const int s = net_.config().image_px;
    const auto [scan_feature, map_feature] =
        net_.embed(image_tensor(scan, s, "scan"), image_tensor(map_crop, s, "map crop"));
    return zncc(scan_feature, map_feature);
  }
  const ModelConfig& config() const override { return net_.config(); }
  std::string conv_kernels() const override { return net_.conv_kernels(); }

 private:
  OffsetMeasurement measure_features(const torch::Tensor& scan_feature,
                                     const torch::Tensor& map_feature, const Pose2& at,
                                     bool with_embedding_distance) {
    const torch::Tensor diff = net_.difference(scan_feature, map_feature);
    const nn::OffsetDistribution d = nn::distribution_from_differences(
        net_.similarity(diff, net_.similarity_bound(scan_feature, map_feature)), net_.grid());
    return to_measurement(d, with_embedding_distance ? diff.abs().mean({2, 3}) : torch::Tensor(),
                          net_.config(), at);
  }

  nn::InferenceNet net_;
};

class MadMeasurement : public MeasurementModel {
 public:
  explicit MadMeasurement(const ModelConfig& config)
      : config_(config), grid_(nn::offset_grid_of(config)) {}
  OffsetMeasurement measure(const cv::Mat& scan, const cv::Mat& map_crop, const Pose2& at,
                            bool /*with_embedding_distance: free here*/) override {
    torch::NoGradGuard no_grad;
    const int s = config_.image_px;
    const torch::Tensor diff =
        nn::difference(image_tensor(scan, s, "scan"), image_tensor(map_crop, s, "map crop"), grid_,
                       config_.res_m_per_px, config_.sampling, true);
    const torch::Tensor mad = diff.abs().mean({2, 3});  // (1, n)
    const torch::Tensor scaled = (mad - mad.mean()) / (mad.std() + 1e-12);
    return to_measurement(nn::distribution_from_differences(scaled, grid_), mad, config_, at);
  }
  double embedding_correlation(const cv::Mat& scan, const cv::Mat& map_crop) override {
    const int s = config_.image_px;
    return zncc(image_tensor(scan, s, "scan"), image_tensor(map_crop, s, "map crop"));
  }
  const ModelConfig& config() const override { return config_; }

 private:
  ModelConfig config_;
  nn::OffsetGrid grid_;
};

}  // namespace

std::vector<OffsetMeasurement> MeasurementModel::measure_crops(const cv::Mat& scan,
                                                               const std::vector<cv::Mat>& crops,
                                                               const std::vector<Pose2>& at,
                                                               bool with_embedding_distance) {
  check_crops(crops, at);
  std::vector<OffsetMeasurement> out;
  for (std::size_t i = 0; i < crops.size(); ++i)
    out.push_back(measure(scan, crops[i], at[i], with_embedding_distance));
  return out;
}

std::unique_ptr<MeasurementModel> make_network_measurement(const std::filesystem::path& weights,
                                                           const std::optional<ModelConfig>& config,
                                                           int threads,
                                                           const InferenceOptions& inference) {
  torch::set_num_threads(threads);
  nn::RallNet net = nn::load_model(weights, config);
  if (config) {
    nlohmann::json have = to_json(net->config), want = to_json(*config);
    for (const char* free_key : {"threads", "device", "preset"}) {
      have.erase(free_key);
      want.erase(free_key);
    }
    if (have != want)
      throw std::invalid_argument(weights.string() + ": its config " + have.dump() +
                                  " differs from the requested " + want.dump());
  }
  return std::make_unique<NetworkMeasurement>(nn::InferenceNet(std::move(net), inference));
}

std::unique_ptr<MeasurementModel> make_mad_measurement(const ModelConfig& config, int threads) {
  torch::set_num_threads(threads);
  return std::make_unique<MadMeasurement>(config);
}

}  // namespace rall::core
