#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "rall/metrics/report.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "rall/tools/example_loop.hpp"
#include "rall/tools/provenance.hpp"
#include "rall/tools/trajectory_plot.hpp"
#include "summary.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

int run_demo(const DemoArgs& args) {
  ExampleLoopConfig config;
  config.seed = args.seed;
  std::cout << "rall demo: generating a " << config.laps << "-lap " << config.block_x_m << " x "
            << config.block_y_m << " m loop with odometry drift (scale +"
            << 100 * config.odom_scale_error << " %, yaw bias "
            << config.odom_yaw_bias_deg_per_frame << " deg/frame), seed " << args.seed << "\n";
  const ExampleLoop loop = make_example_loop(config);

  const fs::path out(args.out);
  metrics::write_trajectory(out / "gt.txt", loop.gt, metrics::TrajectoryFormat::kRall);
  metrics::write_trajectory(out / "est.txt", loop.est, metrics::TrajectoryFormat::kRall);
  metrics::write_covariances(out / "cov.txt", loop.covariances);

  nlohmann::json report = metrics::evaluate_trajectory(loop.gt, loop.est, loop.covariances,
                                                       metrics::EvaluationOptions{});
  report["example"] = {{"kind", "generated loop, dead-reckoned odometry with known drift"},
                       {"laps", config.laps},
                       {"block_x_m", config.block_x_m},
                       {"block_y_m", config.block_y_m},
                       {"odom_scale_error", config.odom_scale_error},
                       {"odom_yaw_bias_deg_per_frame", config.odom_yaw_bias_deg_per_frame},
                       {"odom_sigma_m", config.odom_sigma_m},
                       {"odom_sigma_deg", config.odom_sigma_deg},
                       {"seed", args.seed}};
  report["provenance"] = make_provenance({}, "none");
  metrics::write_text_atomically(out / "report.json", report.dump(2) + "\n");
  plot_trajectories(out / "trajectory.png",
                    {{"ground truth", &loop.gt, {40, 160, 40}},
                     {"odometry (drifting)", &loop.est, {40, 40, 220}}},
                    "rall demo: generated loop, odometry vs GT");
  print_summary(std::cout, report);
  std::cout << "wrote " << (out / "report.json").string() << ", "
            << (out / "trajectory.png").string() << ", gt.txt, est.txt, cov.txt\n";
  return 0;
}

}  // namespace rall::tools
