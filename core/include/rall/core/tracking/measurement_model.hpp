#pragma once
// The measurement of one frame for the trackers, without LibTorch in the interface: the offset
// distribution of the scan against the map cropped at the prior pose `at`.
//   network: the learned model F_{m,r,l,p} (a model file with its config);
//   mad:     the non-learned baseline: identity embeddings, the cost volume's warp, and the mean
//            absolute difference per candidate; the softmin runs on the differences divided by
//            their standard deviation over the candidates (a fixed, scale-free temperature:
//            raw image differences are too small for a softmin to be anything but flat).
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rall/core/inference_options.hpp"
#include "rall/core/model_config.hpp"
#include "rall/core/pose2.hpp"
#include "rall/core/tracking/offset_volume.hpp"

namespace rall::core {

// The measurement a tracker runs; the names are the CLI's and the reports'.
enum class MeasurementKind {
  kNetwork,  // "net": the learned model
  kMad,      // "mad": the mean-absolute-difference baseline
};
inline const char* measurement_kind_name(MeasurementKind kind) {
  return kind == MeasurementKind::kMad ? "mad" : "net";
}

struct OffsetMeasurement {
  Pose2 mean;                // the expected offset d (x̄ ⊞ d is the measured pose)
  Eigen::Vector3d variance;  // of dx [m²], dy [m²], dθ [rad²], from the marginals
  OffsetVolume volume;       // V over the candidate grid, at the prior pose
  // Mean absolute difference of the two embeddings at the most probable candidate, relative to
  // its mean over all candidates: how much better the best candidate matches than the rest,
  // comparable across crops (the softmin is blind to a constant, so the difference vector is
  // not, and a raw distance is smallest where the map is empty). The large-offset search picks
  // its sub-volume by it.
  double embedding_distance = 0.0;
};

class MeasurementModel {
 public:
  virtual ~MeasurementModel() = default;
  // scan, map_crop: CV_32F, config().image_px square (rall/core/model_inputs.hpp).
  // embedding_distance is computed only when asked (a pass over the whole difference tensor
  // that tracking does not need); otherwise it is 0.
  virtual OffsetMeasurement measure(const cv::Mat& scan, const cv::Mat& map_crop, const Pose2& at,
                                    bool with_embedding_distance = false) = 0;
  // One scan against several crops, crops[i] taken at at[i] (the large-offset search's
  // sub-volumes); the network embeds the scan once. The default calls measure() per crop.
  virtual std::vector<OffsetMeasurement> measure_crops(const cv::Mat& scan,
                                                       const std::vector<cv::Mat>& crops,
                                                       const std::vector<Pose2>& at,
                                                       bool with_embedding_distance);
  // Zero-mean normalised cross-correlation of the scan's and the map crop's embeddings, both
  // at the crop's pose (no offset): how well the two branches agree there, needing no
  // offsets. MAD's embeddings are the images themselves.
  virtual double embedding_correlation(const cv::Mat& scan, const cv::Mat& map_crop) = 0;
  virtual const ModelConfig& config() const = 0;
  // The network's U-Net kernels that run (nn::InferenceNet::conv_kernels()); "" without one.
  virtual std::string conv_kernels() const { return ""; }
};

// Loads a model file (config from its metadata unless `config` is given); sets the torch threads.
std::unique_ptr<MeasurementModel> make_network_measurement(const std::filesystem::path& weights,
                                                           const std::optional<ModelConfig>& config,
                                                           int threads,
                                                           const InferenceOptions& inference = {});
std::unique_ptr<MeasurementModel> make_mad_measurement(const ModelConfig& config, int threads);

}  // namespace rall::core
