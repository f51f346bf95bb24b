#include "rall/tools/real_radar_table.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <stdexcept>

namespace rall::tools {

namespace {

constexpr int kBootstrapResamples = 2000;
constexpr const char* kAxes[3] = {"x_m", "y_m", "theta_deg"};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Percentile by linear interpolation between order statistics.
double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double at = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::string triple(const nlohmann::json& stats, const std::string& prefix, bool with_ci) {
  std::string out;
  for (int a = 0; a < 3; ++a) {
    const std::string key = prefix + kAxes[a];
    out += (a ? " / " : "") + fixed_text(stats.at(key).get<double>(), 2);
    if (with_ci) {
      const auto& ci = stats.at("ci95_" + key);
      out += " [" + fixed_text(ci[0].get<double>(), 2) + ", " + fixed_text(ci[1].get<double>(), 2) +
             "]";
    }
  }
  return out;
}

const nlohmann::json* find_row(const nlohmann::json& rows, const std::string& kind) {
  for (const auto& r : rows)
    if (r.at("kind") == kind) return &r;
  return nullptr;
}

// Whether each network meets the RobotCar goal against MAD and zero prediction, one bullet each.
std::vector<std::string> gate_bullets(const nlohmann::json& place) {
  const nlohmann::json* mad = find_row(place.at("rows"), "mad");
  const nlohmann::json* zero = find_row(place.at("rows"), "zero");
  if (!mad || !zero) return {};
  const double ym = mad->at("real").at("mean_abs_y_m").get<double>();
  const double tm = mad->at("real").at("mean_abs_theta_deg").get<double>();
  const double yz = zero->at("real").at("mean_abs_y_m").get<double>();
  const double tz = zero->at("real").at("mean_abs_theta_deg").get<double>();
  std::vector<std::string> bullets;
  for (const auto& r : place.at("rows")) {
    if (r.at("kind") != "network") continue;
    const auto& m = r.at("real");
    const double y = m.at("mean_abs_y_m").get<double>();
    const double t = m.at("mean_abs_theta_deg").get<double>();
    const bool pass = y <= 0.6 * ym && t <= 0.6 * tm && y <= 0.5 * yz && t <= 0.5 * tz;
    bullets.push_back("`" + r.at("method").get<std::string>() + "`: y " + fixed_text(y, 2) +
                      " m = " + fixed_text(y / ym, 2) + "x MAD, " + fixed_text(y / yz, 2) +
                      "x zero; θ " + fixed_text(t, 2) + "° = " + fixed_text(t / tm, 2) + "x MAD, " +
                      fixed_text(t / tz, 2) +
                      "x zero (goal: <= 0.6x MAD and <= 0.5x zero in both): **" +
                      (pass ? "met" : "not met") + "**");
  }
  return bullets;
}

// "tab:real-radar-" and the place's name and range, with only letters, digits and '-'.
std::string place_label(const std::string& name, double range_m) {
  std::string label = "tab:real-radar-";
  for (char c : name + "-" + fixed_text(range_m, 0) + "m") {
    label += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  }
  return label;
}

TableSection place_section(const nlohmann::json& block, const nlohmann::json& place) {
  const int scans = place.at("scans").get<int>();
  TableSection section;
  section.heading = place.at("name").get<std::string>() + ", offsets within ±" +
                    fixed_text(block.at("range_m").get<double>(), 0) + " m / ±" +
                    fixed_text(block.at("range_deg").get<double>(), 0) + "° (" +
                    std::to_string(scans) + (scans == 1 ? " scan × " : " scans × ") +
                    std::to_string(place.at("offsets_per_scan").get<int>()) + " offsets; " +
                    place.at("sensor").get<std::string>() + ")";
  section.label =
      place_label(place.at("name").get<std::string>(), block.at("range_m").get<double>());
  const nlohmann::json& ground_truth = place.at("ground_truth");
  std::string truth = "Ground truth: " + ground_truth.at("method").get<std::string>();
  if (ground_truth.contains("uncertainty_m")) {
    truth += " (about ±" + fixed_text(ground_truth["uncertainty_m"].get<double>(), 1) + " m)";
  }
  section.paragraphs = {truth + "."};
  TableGrid& grid = section.grid;
  grid.header = {"method",
                 "radar",
                 "mean abs error [95 % CI]",
                 "median abs",
                 "within 1 m and 1°",
                 "embedding corr. at truth"};
  grid.align = {ColumnAlign::kLeft, ColumnAlign::kLeft,  ColumnAlign::kLeft,
                ColumnAlign::kLeft, ColumnAlign::kRight, ColumnAlign::kRight};
  for (const auto& row : place.at("rows")) {
    if (!grid.rows.empty()) grid.rule_before_row.push_back(grid.rows.size());
    for (const char* source : {"real", "simulated"}) {
      const auto& s = row.at(source);
      grid.rows.push_back(
          {std::string(source) == "real" ? row.at("method").get<std::string>() : "", source,
           triple(s, "mean_abs_", true), triple(s, "median_abs_", false),
           fixed_text(s.at("fraction_within_1m_1deg").get<double>(), 2),
           fixed_text(row.at("embedding_correlation").at(source).get<double>(), 3)});
    }
  }
  if (place.at("dataset") == "RobotCar") section.bullets = gate_bullets(place);
  return section;
}

}  // namespace

nlohmann::json offset_error_stats(const std::vector<std::vector<OffsetErrorXyt>>& per_scan,
                                  uint64_t seed) {
  std::vector<OffsetErrorXyt> all;
  for (const auto& s : per_scan) all.insert(all.end(), s.begin(), s.end());
  if (all.empty()) throw std::invalid_argument("offset_error_stats: no errors");
  const bool by_scan = per_scan.size() > 1;
  // The resampled units: each scan's errors (by_scan) or each single offset.
  std::vector<std::vector<OffsetErrorXyt>> units;
  if (by_scan)
    units = per_scan;
  else
    for (const auto& e : all) units.push_back({e});
  nlohmann::json j;
  j["scans"] = per_scan.size();
  j["offsets"] = all.size();
  j["bootstrap_unit"] = by_scan ? "scans" : "offsets";
  std::mt19937_64 engine(seed);
  std::vector<std::array<double, 3>> resampled_means;
  for (int b = 0; b < kBootstrapResamples; ++b) {
    std::array<double, 3> sum{0, 0, 0};
    std::size_t n = 0;
    for (std::size_t u = 0; u < units.size(); ++u) {
      const auto& unit = units[engine() % units.size()];
      for (const auto& e : unit) {
        for (int a = 0; a < 3; ++a) sum[a] += std::abs(e[a]);
        ++n;
      }
    }
    resampled_means.push_back({sum[0] / n, sum[1] / n, sum[2] / n});
  }
  int within = 0;
  for (const auto& e : all) within += std::hypot(e[0], e[1]) <= 1.0 && std::abs(e[2]) <= 1.0;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> abs_errors, means;
    for (const auto& e : all) abs_errors.push_back(std::abs(e[a]));
    for (const auto& m : resampled_means) means.push_back(m[a]);
    double mean = 0;
    for (double v : abs_errors) mean += v;
    mean /= static_cast<double>(abs_errors.size());
    j[std::string("mean_abs_") + kAxes[a]] = mean;
    j[std::string("ci95_mean_abs_") + kAxes[a]] = {percentile(means, 0.025),
                                                   percentile(means, 0.975)};
    j[std::string("median_abs_") + kAxes[a]] = median(abs_errors);
  }
  j["fraction_within_1m_1deg"] = static_cast<double>(within) / static_cast<double>(all.size());
  return j;
}

TableDocument real_radar_document(const nlohmann::json& report) {
  TableDocument doc;
  doc.title = "Measurement on real radar";
  doc.intro = {
      "Generated by `rall table real` from real_radar.json. Each real scan is measured at "
      "offsets drawn uniformly over the block's range; the simulated rows are our simulator's "
      "radar rendered at the same poses and measured at the same offsets (simulated radar, not "
      "the datasets'). Errors are mean absolute x / y / θ (m, m, °) with 95 % bootstrap "
      "intervals; the embedding correlation is that of the scan's and the map's embeddings at "
      "the true pose (raw images for MAD and zero)."};
  for (const auto& block : report.at("blocks")) {
    for (const auto& place : block.at("places"))
      doc.sections.push_back(place_section(block, place));
  }
  return doc;
}

std::string real_radar_markdown(const nlohmann::json& report) {
  return render_markdown(real_radar_document(report));
}

}  // namespace rall::tools
