#include "summary.hpp"

#include <cstdio>
#include <string>

namespace rall::tools {

namespace {

std::string num(const nlohmann::json& j, const char* key, const char* fmt = "%.3f") {
  if (!j.contains(key) || !j[key].is_number()) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, j[key].get<double>());
  return buffer;
}

}  // namespace

void print_summary(std::ostream& out, const nlohmann::json& r) {
  out << "frames " << r.value("frames", 0) << ", GT path " << num(r, "length_m", "%.1f") << " m\n";
  if (r.contains("association") && r["association"].value("by", "") == "timestamp") {
    const auto& a = r["association"];
    out << "paired by timestamp: " << a.value("matched", 0) << " pairs (unmatched: GT "
        << a.value("gt_unmatched", 0) << ", estimate " << a.value("est_unmatched", 0)
        << "; largest |dt| " << num(a, "max_abs_diff_s", "%.3f") << " s)\n";
  } else if (r.contains("association")) {
    out << "paired by index: " << r["association"].value("why", "") << "\n";
  }
  const auto& ate = r["ate"];
  out << "ATE (align " << ate.value("align", "?") << "): trans RMSE " << num(ate, "trans_rmse_m")
      << " m, median " << num(ate, "trans_median_m") << " m; rot RMSE " << num(ate, "rot_rmse_deg")
      << " deg, median " << num(ate, "rot_median_deg") << " deg\n";
  const auto& kitti = r["kitti"];
  out << "KITTI drift: " << num(kitti, "trans_pct") << " %, " << num(kitti, "rot_deg_per_100m")
      << " deg/100m over " << kitti.value("segments", 0) << " segments\n";
  const auto& rpg = r["rpg"];
  out << "RPG relative (" << rpg.value("align", "?") << " scale " << num(rpg, "scale", "%.4f")
      << "): trans " << num(rpg, "trans_pct_mean") << " % mean, " << num(rpg, "trans_pct_median")
      << " % median; yaw " << num(rpg, "yaw_deg_mean") << " deg mean\n";
  const auto& rpe = r["rpe"];
  out << "RPE (" << num(rpe, "delta", "%g") << " " << rpe.value("delta_unit", "frames")
      << (rpe.value("all_pairs", false) ? ", all pairs" : "") << ", " << rpe.value("pairs", 0)
      << " pairs): trans " << num(rpe, "trans_mean_m", "%.4f") << " +- "
      << num(rpe, "trans_std_m", "%.4f") << " m (RMSE " << num(rpe, "trans_rmse_m", "%.4f")
      << "); rot " << num(rpe, "rot_mean_deg", "%.4f") << " +- " << num(rpe, "rot_std_deg", "%.4f")
      << " deg\n";
  if (r.contains("nees")) {
    const auto& nees = r["nees"];
    out << "NEES: mean " << num(nees, "mean") << " (3 if consistent), "
        << num(nees, "frac_in_chi2_95") << " of frames inside the 95 % bound\n";
  }
}

}  // namespace rall::tools
