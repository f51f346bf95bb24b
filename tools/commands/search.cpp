// `rall search`: large-offset matching by subspace division over sampled frames and offsets.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>

#include "commands/frame_span.hpp"
#include "commands/localization.hpp"
#include "commands/sequence_inputs.hpp"
#include "rall/base/atomic_write.hpp"
#include "rall/core/model_inputs.hpp"
#include "rall/core/progress.hpp"
#include "rall/core/tracking/offset_search.hpp"
#include "rall/metrics/offset_error.hpp"
#include "rall/metrics/report.hpp"
#include "rall/tools/provenance.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

double uniform(std::mt19937_64& engine, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(engine() >> 11) * 0x1.0p-53);
}

}  // namespace

int run_search(const SearchArgs& args) {
  const core::InferenceOptions inference =
      core::inference_options_from_names(args.precision, args.conv_kernel);
  const core::Precision precision = inference.precision;
  const core::ModelConfig config =
      args.measurement == core::MeasurementKind::kMad
          ? core::load_config(args.preset.empty() ? "quick" : args.preset)
      : args.preset.empty() ? core::model_file_config(args.weights)
                            : core::load_config(args.preset);
  if (args.measurement == core::MeasurementKind::kNetwork && args.weights.empty())
    throw std::invalid_argument("--measurement net needs --weights");
  const auto model =
      args.measurement == core::MeasurementKind::kNetwork
          ? core::make_network_measurement(args.weights, config, args.threads, inference)
          : core::make_mad_measurement(config, args.threads);
  SequenceInputs inputs(args.sequence, config);
  const auto [first, end] =
      parse_frame_span(args.frames, static_cast<int>(inputs.sequence().size()));
  const core::OffsetSearchParams params{args.range_m, args.range_deg};
  const double offset_m = args.offset_range_m < 0 ? args.range_m : args.offset_range_m;
  const double offset_deg = args.offset_range_deg < 0 ? args.range_deg : args.offset_range_deg;
  std::mt19937_64 engine(args.seed);
  std::vector<metrics::Offset> estimated, truth;
  nlohmann::json samples = nlohmann::json::array();
  const auto start = std::chrono::steady_clock::now();
  core::Progress progress("search: sample", core::progress_mode(args.quiet));
  for (int s = 0; s < args.samples; ++s) {
    const int frame = first + static_cast<int>(uniform(engine, 0, end - first));
    const core::Pose2 d{uniform(engine, -offset_m, offset_m), uniform(engine, -offset_m, offset_m),
                        uniform(engine, -offset_deg, offset_deg) * M_PI / 180.0};
    const core::Pose2 gt = inputs.gt().at(frame);
    const core::Pose2 prior = core::prior_for_offset(gt, d);
    const cv::Mat scan = inputs.scan(frame);
    const core::OffsetSearchResult r = core::search_offset(
        *model, scan, [&](const core::Pose2& p) { return inputs.map_crop(p); }, prior, params);
    estimated.push_back({r.offset.x, r.offset.y, r.offset.theta});
    truth.push_back({d.x, d.y, d.theta});
    samples.push_back({{"frame", frame},
                       {"truth_offset", {d.x, d.y, d.theta * 180 / M_PI}},
                       {"found_offset", {r.offset.x, r.offset.y, r.offset.theta * 180 / M_PI}},
                       {"embedding_distance", r.embedding_distance},
                       {"prior_embedding_distance", r.prior_embedding_distance}});
    progress.update(s + 1, args.samples);
  }
  progress.finish();
  const metrics::OffsetErrorResult e = metrics::compute_offset_error(estimated, truth);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json report = {
      {"sequence", inputs.sequence().description().name},
      {"radar_source", datasets::name_of(inputs.sequence().description().radar_source)},
      {"measurement", core::measurement_kind_name(args.measurement)},
      {"weights", args.weights},
      {"precision",
       args.measurement == core::MeasurementKind::kNetwork ? core::precision_name(precision) : ""},
      {"conv_kernels", model->conv_kernels()},
      {"config", core::to_json(config)},
      {"search_range_m", args.range_m},
      {"search_range_deg", args.range_deg},
      {"offset_range_m", offset_m},
      {"offset_range_deg", offset_deg},
      {"subvolumes", core::subvolume_centres(config, params).size()},
      {"offset_error", metrics::to_json(e)},
      {"seconds_per_sample", seconds / std::max(1, args.samples)},
      {"samples", samples}};
  std::vector<fs::path> hashed = {inputs.sequence().dir() / "sequence.json"};
  if (!args.weights.empty()) hashed.push_back(args.weights);
  report["provenance"] =
      make_provenance(hashed, datasets::name_of(inputs.sequence().description().radar_source));
  base::write_text_atomically(args.out, report.dump(2) + "\n");
  std::cout << "rall search: " << args.samples << " samples of " << report["sequence"]
            << ": mean abs error " << e.x_mean_abs_m << " m, " << e.y_mean_abs_m << " m, "
            << e.theta_mean_abs_deg << " deg -> " << args.out << "\n";
  return 0;
}

}  // namespace rall::tools
