// `rall table real`: the measurement model on real radar (the RobotCar sample, the MulRan
// frame, any real sequence), beside MAD and zero prediction, and on simulated scans at the same
// poses and offsets. Writes real_radar.json and real_radar.md.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include <opencv2/imgproc.hpp>
#include "commands/commands.hpp"
#include "rall/core/model_inputs.hpp"
#include "rall/core/png_write.hpp"
#include "rall/core/tracking/measurement_model.hpp"

#include "rall/base/random.hpp"
#include "rall/datasets/model_scan.hpp"
#include "rall/tools/provenance.hpp"
#include "rall/tools/real_radar_table.hpp"
#include "rall/tools/real_samples.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr uint64_t kOffsetStream = 0x7265616c;

enum class MethodKind { kNetwork, kMad, kZero };

struct Method {
  std::string label;
  MethodKind kind = MethodKind::kZero;
  fs::path weights;
  std::unique_ptr<core::MeasurementModel> model;  // null for zero prediction
};

std::string kind_name(MethodKind k) {
  return k == MethodKind::kNetwork ? "network" : k == MethodKind::kMad ? "mad" : "zero";
}

// results/models/quick-l12/model.safetensors -> quick-l12; .../best.safetensors -> quick-l12/best
std::string model_label(const fs::path& weights) {
  const std::string folder = weights.parent_path().filename().string();
  const std::string stem = weights.stem().string();
  if (folder.empty()) return stem;
  return stem == "model" ? folder : folder + "/" + stem;
}

struct Block {
  core::ModelConfig config;  // the range, and MAD's config
  std::vector<Method> methods;
};

// MAD's config for a block: the preset of that range (quick at +-4, paper at +-6), else the
// first model's geometry without its scan filter.
core::ModelConfig mad_config(const core::ModelConfig& model) {
  for (const char* preset : {"quick", "paper"}) {
    const core::ModelConfig c = core::preset_config(preset);
    if (c.offset_range_m == model.offset_range_m && c.offset_range_deg == model.offset_range_deg)
      return c;
  }
  core::ModelConfig c = model;
  c.scan_filter = {};
  return c;
}

std::vector<Block> make_blocks(const TableRealArgs& args, const core::InferenceOptions& inference) {
  std::map<std::pair<double, double>, Block> by_range;
  for (const std::string& w : args.weights) {
    Method m;
    m.kind = MethodKind::kNetwork;
    m.weights = w;
    m.label = model_label(w);
    m.model = core::make_network_measurement(w, std::nullopt, args.threads, inference);
    const core::ModelConfig& c = m.model->config();
    Block& b = by_range[{c.offset_range_m, c.offset_range_deg}];
    if (b.methods.empty()) b.config = c;
    b.methods.push_back(std::move(m));
  }
  std::vector<Block> blocks;
  for (auto& [range, b] : by_range) {
    Method mad;
    mad.kind = MethodKind::kMad;
    mad.label = "MAD";
    mad.model = core::make_mad_measurement(mad_config(b.config), args.threads);
    b.methods.push_back(std::move(mad));
    Method zero;
    zero.label = "zero prediction";
    b.methods.push_back(std::move(zero));
    blocks.push_back(std::move(b));
  }
  return blocks;
}

// The offsets of scan s: uniform per axis over the block's range, the same for every method.
std::vector<core::Pose2> draw_offsets(const core::ModelConfig& c, uint64_t seed, int place,
                                      int scan, int count) {
  base::Random rng(base::stream_seed(seed, kOffsetStream, place * 100000 + scan));
  std::vector<core::Pose2> out;
  for (int k = 0; k < count; ++k) {
    core::Pose2 d;
    d.x = rng.uniform(-c.offset_range_m, c.offset_range_m);
    d.y = rng.uniform(-c.offset_range_m, c.offset_range_m);
    d.theta = rng.uniform(-c.offset_range_deg, c.offset_range_deg) / kRadToDeg;
    out.push_back(d);
  }
  return out;
}

struct SourceResult {
  std::vector<std::vector<OffsetErrorXyt>> errors;  // per scan
  double correlation_sum = 0.0;
};

SourceResult measure_scans(Method& m, const RealScanSet& set,
                           const std::vector<core::PolarScan>& scans,
                           const std::vector<std::vector<core::Pose2>>& offsets) {
  SourceResult r;
  std::unique_ptr<datasets::ModelScanImages> images;
  if (m.model)
    images = std::make_unique<datasets::ModelScanImages>(m.model->config(), set.map_info.res_m);
  for (std::size_t s = 0; s < scans.size(); ++s) {
    std::vector<core::Pose2> estimates(offsets[s].size());  // zero prediction: all zero
    if (m.model) {
      const core::ModelConfig& config = m.model->config();
      const cv::Mat scan = (*images)(scans[s]);
      r.correlation_sum += m.model->embedding_correlation(
          scan, core::model_map_crop(set.map, set.map_info, set.poses[s], config));
      // One call per scan: the network embeds the scan once for all its offsets.
      std::vector<core::Pose2> priors;
      std::vector<cv::Mat> crops;
      for (const core::Pose2& d : offsets[s]) {
        priors.push_back(core::prior_for_offset(set.poses[s], d));
        crops.push_back(core::model_map_crop(set.map, set.map_info, priors.back(), config));
      }
      const auto measured = m.model->measure_crops(scan, crops, priors, false);
      for (std::size_t k = 0; k < measured.size(); ++k) estimates[k] = measured[k].mean;
    }
    std::vector<OffsetErrorXyt> errors;
    for (std::size_t k = 0; k < offsets[s].size(); ++k) {
      const core::Pose2& d = offsets[s][k];
      errors.push_back({estimates[k].x - d.x, estimates[k].y - d.y,
                        core::wrap_angle(estimates[k].theta - d.theta) * kRadToDeg});
    }
    r.errors.push_back(std::move(errors));
  }
  return r;
}

cv::Mat labelled_tile(const cv::Mat& model_image, const std::string& text) {
  cv::Mat tile, bgr;
  model_image.convertTo(tile, CV_8UC1, 255.0 * 2.0);  // doubled for viewing
  cv::cvtColor(tile, bgr, cv::COLOR_GRAY2BGR);
  cv::putText(bgr, text, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 220, 255}, 1);
  return bgr;
}

// real_radar.png: per place, its first scan as each distinct scan filter makes the model's
// input, real and simulated, beside the map crop at the truth.
cv::Mat inputs_picture(const std::vector<Block>& blocks, const std::vector<RealScanSet>& places,
                       const std::vector<std::vector<core::PolarScan>>& simulated) {
  std::vector<core::ModelConfig> configs;
  for (const Block& b : blocks)
    for (const Method& m : b.methods) {
      if (!m.model) continue;
      bool seen = false;
      for (const auto& c : configs)
        seen |= c.image_px == m.model->config().image_px &&
                c.res_m_per_px == m.model->config().res_m_per_px &&
                c.scan_filter.kind == m.model->config().scan_filter.kind;
      if (!seen) configs.push_back(m.model->config());
    }
  std::vector<cv::Mat> rows;
  for (std::size_t p = 0; p < places.size(); ++p) {
    const RealScanSet& set = places[p];
    for (const core::ModelConfig& c : configs) {
      datasets::ModelScanImages images(c, set.map_info.res_m);
      const std::string filter = core::scan_filter_name(c.scan_filter.kind);
      cv::Mat row;
      cv::hconcat(
          std::vector<cv::Mat>{
              labelled_tile(core::model_map_crop(set.map, set.map_info, set.poses[0], c),
                            set.name + ": map"),
              labelled_tile(images(set.scans[0]), "real, filter " + filter),
              labelled_tile(images(simulated[p][0]), "simulated, filter " + filter)},
          row);
      if (!rows.empty() && row.cols != rows[0].cols) continue;  // one tile size per picture
      rows.push_back(row);
    }
  }
  cv::Mat picture;
  cv::vconcat(rows, picture);
  return picture;
}

}  // namespace

int run_table_real(const TableRealArgs& args) {
  if (args.weights.empty()) throw std::invalid_argument("rall table real: give --weights");
  const core::InferenceOptions inference =
      core::inference_options_from_names(args.precision, args.conv_kernel);
  const core::Precision precision = inference.precision;
  const auto start = std::chrono::steady_clock::now();
  std::vector<RealScanSet> places = {load_robotcar_sample(args.data),
                                     load_mulran_sample(args.data)};
  for (const std::string& dir : args.sequences)
    places.push_back(load_real_sequence(dir, args.sequence_frames));
  const sim::RadarSimParams sim_params;
  std::vector<std::vector<core::PolarScan>> simulated;
  std::vector<fs::path> inputs;
  for (const RealScanSet& p : places) {
    simulated.push_back(simulate_at_poses(p, sim_params, args.seed));
    inputs.insert(inputs.end(), p.inputs.begin(), p.inputs.end());
  }
  for (const std::string& w : args.weights) inputs.push_back(w);
  std::vector<Block> blocks = make_blocks(args, inference);
  if (args.check_ground_truth)
    for (RealScanSet& p : places)
      p.ground_truth["per_scan_map_correlation_check"] = check_poses_by_map_correlation(p);

  nlohmann::json report;
  report["sim_params"] = sim::to_json(sim_params);
  report["sim_seed"] = args.seed;
  report["offset_seed"] = args.seed;
  report["threads"] = args.threads;
  report["precision"] = core::precision_name(precision);
  std::string conv_kernels;
  for (const Block& b : blocks)
    for (const Method& m : b.methods)
      if (m.kind == MethodKind::kNetwork && conv_kernels.empty())
        conv_kernels = m.model->conv_kernels();
  report["conv_kernels"] = conv_kernels;
  report["blocks"] = nlohmann::json::array();
  for (Block& block : blocks) {
    nlohmann::json jb = {{"range_m", block.config.offset_range_m},
                         {"range_deg", block.config.offset_range_deg},
                         {"offset_steps", block.config.offset_steps},
                         {"places", nlohmann::json::array()}};
    for (std::size_t p = 0; p < places.size(); ++p) {
      const RealScanSet& set = places[p];
      const int per_scan = set.scans.size() == 1 ? args.single_scan_offsets : args.offsets_per_scan;
      std::vector<std::vector<core::Pose2>> offsets;
      for (std::size_t s = 0; s < set.scans.size(); ++s)
        offsets.push_back(draw_offsets(block.config, args.seed, static_cast<int>(p),
                                       static_cast<int>(s), per_scan));
      nlohmann::json jp = {{"name", set.name},
                           {"dataset", set.dataset},
                           {"sensor", set.sensor.name},
                           {"scans", set.scans.size()},
                           {"offsets_per_scan", per_scan},
                           {"ground_truth", set.ground_truth},
                           {"rows", nlohmann::json::array()}};
      for (Method& m : block.methods) {
        const SourceResult real = measure_scans(m, set, set.scans, offsets);
        const SourceResult sim = measure_scans(m, set, simulated[p], offsets);
        const double n = static_cast<double>(set.scans.size());
        nlohmann::json row = {
            {"method", m.label},
            {"kind", kind_name(m.kind)},
            {"real", offset_error_stats(real.errors, args.seed)},
            {"simulated", offset_error_stats(sim.errors, args.seed)},
            {"embedding_correlation",
             {{"real", real.correlation_sum / n}, {"simulated", sim.correlation_sum / n}}}};
        row["real"]["radar_source"] = "real";
        row["simulated"]["radar_source"] = "simulated";
        if (m.model)
          row["scan_filter"] = core::scan_filter_name(m.model->config().scan_filter.kind);
        if (!m.weights.empty()) row["weights"] = m.weights.string();
        jp["rows"].push_back(row);
        if (!args.quiet)
          std::fprintf(
              stderr, "table real: ±%.0f m %s %-28s real y %.2f m θ %.2f°  (%.0f s)\n",
              block.config.offset_range_m, set.name.c_str(), m.label.c_str(),
              row["real"]["mean_abs_y_m"].get<double>(),
              row["real"]["mean_abs_theta_deg"].get<double>(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      }
      jb["places"].push_back(jp);
    }
    report["blocks"].push_back(jb);
  }
  report["seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report["provenance"] = make_provenance(inputs, "real");
  report["provenance"]["note"] =
      "rows carry real and simulated statistics side by side; radar_source is per statistic";
  const fs::path out(args.out);
  fs::create_directories(out);
  write_table_files(out, "real_radar", report, real_radar_document(report));
  core::write_png_atomically(out / "real_radar.png", inputs_picture(blocks, places, simulated));
  std::cout << "rall table real: " << (out / "real_radar.json").string() << ", "
            << (out / "real_radar.md").string() << ", " << (out / "real_radar.tex").string()
            << "\n";
  return 0;
}

}  // namespace rall::tools
