#include "commands/track_diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rall/base/atomic_write.hpp"
#include "rall/core/tracking/pose_tracker.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/metrics/nees.hpp"

namespace rall::tools {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

double error_m(const core::Pose2& est, const core::Pose2& gt) {
  return std::hypot(est.x - gt.x, est.y - gt.y);
}

}  // namespace

void write_odometry_csv(const std::filesystem::path& path, const core::TrackRecord& r, int first) {
  std::ostringstream s;
  s << "frame,status,features,inliers,near_return_fraction,scan_informative,process_sigma_x_m,"
       "process_sigma_y_m,process_sigma_theta_deg,measured_std_m,ess\n";
  for (std::size_t i = 0; i < r.diagnostics.size(); ++i) {
    const core::FrameDiagnostics& d = r.diagnostics[i];
    s << first + static_cast<int>(i) << "," << (d.status ? core::to_string(*d.status) : "recorded")
      << "," << d.features << "," << d.inliers << "," << d.near_return_fraction << ","
      << (d.scan_informative ? 1 : 0) << "," << d.process_sigma.x() << "," << d.process_sigma.y()
      << "," << d.process_sigma.z() * kDegPerRad << "," << d.measured_std_m << "," << d.ess << "\n";
  }
  base::write_text_atomically(path, s.str());
}

nlohmann::json odometry_summary(const core::TrackRecord& r) {
  nlohmann::json counts = nlohmann::json::object();
  int rejected = 0, steps = 0, not_measured = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < r.diagnostics.size(); ++i) {
    const core::FrameDiagnostics& d = r.diagnostics[i];
    const std::string name = d.status ? core::to_string(*d.status) : "recorded";
    counts[name] = counts.value(name, 0) + 1;
    rejected += d.status && core::is_rejected(*d.status);
    not_measured += d.measured_std_m < 0;
    if (i == 0) continue;  // the run's first frame has no step
    ++steps;
    sum += d.process_sigma;
    max = max.cwiseMax(d.process_sigma);
  }
  const Eigen::Vector3d mean = steps > 0 ? Eigen::Vector3d(sum / steps) : sum;
  return {{"status_counts", counts},
          {"rejected_steps", rejected},
          // no measurement update: dropped sweeps and those that cannot carry a match
          {"frames_not_measured", not_measured},
          {"process_sigma",
           {{"mean_x_m", mean.x()},
            {"mean_y_m", mean.y()},
            {"mean_theta_deg", mean.z() * kDegPerRad},
            {"max_x_m", max.x()},
            {"max_y_m", max.y()},
            {"max_theta_deg", max.z() * kDegPerRad}}}};
}

nlohmann::json recovery_summary(const core::TrackRecord& r, int first, bool enabled) {
  nlohmann::json frames = nlohmann::json::array(), events = nlohmann::json::array();
  int false_trips = 0, declined = 0;
  for (const core::RecoveryEvent& e : r.recoveries) {
    const std::size_t declared = static_cast<std::size_t>(e.declared_frame - first);
    const std::size_t at = static_cast<std::size_t>(e.frame - first);
    // A recovery searching on the frame it was declared replaced that frame's estimate: the
    // error when declared is the one before the search.
    const double declared_error = e.declared_frame == e.frame
                                      ? error_m(e.before, r.gt.at(at))
                                      : error_m(r.estimates.at(declared), r.gt.at(declared));
    const bool false_trip = declared_error < kFalseTripBoundM;
    false_trips += false_trip;
    declined += !e.accepted;
    frames.push_back(e.frame);
    events.push_back(
        {{"declared_frame", e.declared_frame},
         {"frame", e.frame},
         {"trigger", core::lost_trigger_name(static_cast<core::LostTrigger>(e.trigger))},
         {"error_declared_m", declared_error},
         {"error_before_m", error_m(e.before, r.gt.at(at))},
         {"error_after_m", error_m(e.after, r.gt.at(at))},
         {"heading_error_before_deg",
          std::abs(core::wrap_angle(e.before.theta - r.gt.at(at).theta)) * kDegPerRad},
         {"heading_error_after_deg",
          std::abs(core::wrap_angle(e.after.theta - r.gt.at(at).theta)) * kDegPerRad},
         {"subvolumes", e.subvolumes},
         {"accepted", e.accepted},
         {"embedding_distance", e.embedding_distance},
         {"prior_embedding_distance", e.prior_embedding_distance},
         {"searches", e.searches},
         {"confirm_offset_m", e.confirm_offset_m},
         {"confirm_offset_deg", e.confirm_offset_deg},
         {"false_trip", false_trip}});
  }
  return {{"enabled", enabled},
          {"frames", frames},
          {"count", r.recoveries.size()},
          {"declined", declined},  // searches that did not move the filter
          {"false_trips", false_trips},
          {"false_trip_bound_m", kFalseTripBoundM},
          {"events", events}};
}

nlohmann::json faults_summary(const std::vector<core::ScanFault>& faults) {
  nlohmann::json j = nlohmann::json::array();
  for (const core::ScanFault& f : faults)
    j.push_back({{"kind", core::fault_kind_name(f.kind)},
                 {"frames", {f.first, f.end}},
                 {"spec", core::to_string(f)}});
  return j;
}

nlohmann::json nees_tracked(const core::TrackRecord& r) {
  const std::vector<double> nees = metrics::nees_values(
      datasets::to_trajectory(r.gt), datasets::to_trajectory(r.estimates), r.covariances);
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < nees.size() && i < r.gt.size(); ++i) {
    if (error_m(r.estimates[i], r.gt[i]) >= kTrackedBoundM) continue;
    sum += nees[i];
    ++n;
  }
  return {{"mean_tracked", n > 0 ? nlohmann::json(sum / n) : nlohmann::json(nullptr)},
          {"tracked_frames", n},
          {"tracked_bound_m", kTrackedBoundM}};
}

nlohmann::json fractions_within(const std::vector<double>& e) {
  auto within = [&](double bound) {
    if (e.empty()) return 0.0;
    return static_cast<double>(
               std::count_if(e.begin(), e.end(), [bound](double v) { return v <= bound; })) /
           e.size();
  };
  return {{"fraction_within_1m", within(1.0)},
          {"fraction_within_2m", within(2.0)},
          {"fraction_within_4m", within(4.0)}};
}

}  // namespace rall::tools
