#include "rall/sim/radar_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "radar_quantiser.hpp"
#include "speckle_field.hpp"

#include "rall/base/random.hpp"

namespace rall::sim {

namespace {

constexpr uint64_t kFrameStream = 10;
constexpr double kSweepS = 0.25;  // one revolution at 4 Hz

double db_to_power(double db) {
  return std::pow(10.0, db / 10.0);
}

// Where one traced ray leaves the world raster: per-step cell coordinates advance linearly.
struct RayGeometry {
  double col0, row0, dcol, drow;  // continuous pixel coordinates at r = 0 and per metre
};

RayGeometry ray_geometry(const core::MapInfo& info, const core::Pose2& pose, double body_angle) {
  const double ux = std::cos(pose.theta + body_angle), uy = std::sin(pose.theta + body_angle);
  const Eigen::Vector2d origin = core::world_to_pixel(info, pose.x, pose.y);
  return {origin.x(), origin.y(), -uy / info.res_m, -ux / info.res_m};
}

// [entry, exit] ranges of a ray through a car, or false when it misses.
bool ray_hits_car(const core::Pose2& pose, double body_angle, const CarBox& car, double* r_in,
                  double* r_out) {
  const double ux = std::cos(pose.theta + body_angle), uy = std::sin(pose.theta + body_angle);
  const double c = std::cos(car.theta), s = std::sin(car.theta);
  const double ox = c * (pose.x - car.x) + s * (pose.y - car.y);
  const double oy = -s * (pose.x - car.x) + c * (pose.y - car.y);
  const double dx = c * ux + s * uy, dy = -s * ux + c * uy;
  double lo = 0.0, hi = INFINITY;
  const double o[2] = {ox, oy}, d[2] = {dx, dy};
  const double half[2] = {0.5 * car.length_m, 0.5 * car.width_m};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (std::abs(o[k]) > half[k]) return false;
      continue;
    }
    double t0 = (-half[k] - o[k]) / d[k], t1 = (half[k] - o[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  if (hi <= lo) return false;
  *r_in = lo;
  *r_out = hi;
  return true;
}

// Exponentially decaying sidelobes on both sides of every return, in O(bins). The two
// recursions run along rows; eight rows at a time keep eight independent chains in flight.
void add_range_sidelobes(cv::Mat& power, double gain, double decay_per_bin) {
  constexpr int kRows = 8;
  const int bins = power.cols;
  std::vector<float> fwd(static_cast<std::size_t>(kRows) * bins), bwd(fwd.size());
  for (int a0 = 0; a0 < power.rows; a0 += kRows) {
    const int n = std::min(kRows, power.rows - a0);
    float* p[kRows];
    float acc[kRows];
    for (int r = 0; r < n; ++r) p[r] = power.ptr<float>(a0 + r);
    std::fill(acc, acc + kRows, 0.0f);
    for (int j = 0; j < bins; ++j)
      for (int r = 0; r < n; ++r)
        fwd[r * bins + j] = acc[r] = static_cast<float>(acc[r] * decay_per_bin) + p[r][j];
    std::fill(acc, acc + kRows, 0.0f);
    for (int j = bins - 1; j >= 0; --j)
      for (int r = 0; r < n; ++r)
        bwd[r * bins + j] = acc[r] = static_cast<float>(acc[r] * decay_per_bin) + p[r][j];
    for (int r = 0; r < n; ++r) {
      const float* f = &fwd[r * bins];
      const float* b = &bwd[r * bins];
      for (int j = 0; j < bins; ++j)
        p[r][j] += static_cast<float>(gain * std::max(0.0f, f[j] + b[j] - 2 * p[r][j]));
    }
  }
}

// The beam's flat sidelobe pedestal: the mean over +-halfwidth azimuths, circularly.
void add_azimuth_pedestal(cv::Mat& power, double gain, int halfwidth) {
  if (halfwidth <= 0 || gain <= 0.0) return;
  const int n = power.rows, bins = power.cols;
  // Prefix sums in double over the rows repeated three times: a running float sum would drift
  // below zero next to strong returns. Only rows first..last of the prefix are read; the ones
  // before are summed without being kept (the same additions in the same order).
  const int first = std::max(0, n - halfwidth), last = std::min(3 * n, 2 * n + halfwidth);
  std::vector<double> prefix(static_cast<std::size_t>(last - first + 1) * bins, 0.0);
  std::vector<double> running(static_cast<std::size_t>(bins), 0.0);
  for (int r = 0; r < first; ++r) {
    const float* row = power.ptr<float>(r % n);
    for (int j = 0; j < bins; ++j) running[j] += row[j];
  }
  std::copy(running.begin(), running.end(), prefix.begin());
  for (int r = first; r < last; ++r) {
    const float* row = power.ptr<float>(r % n);
    const double* prev = &prefix[static_cast<std::size_t>(r - first) * bins];
    double* next = &prefix[static_cast<std::size_t>(r + 1 - first) * bins];
    for (int j = 0; j < bins; ++j) next[j] = prev[j] + row[j];
  }
  const double scale = gain / (2 * halfwidth + 1);
  cv::Mat pedestal(power.size(), CV_32F);
  for (int a = 0; a < n; ++a) {
    const double* hi = &prefix[static_cast<std::size_t>(n + a + halfwidth + 1 - first) * bins];
    const double* lo = &prefix[static_cast<std::size_t>(n + a - halfwidth - first) * bins];
    float* out = pedestal.ptr<float>(a);
    for (int j = 0; j < bins; ++j) out[j] = static_cast<float>(scale * (hi[j] - lo[j]));
  }
  power += pedestal;
}

int floor_div(int a, int b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

double kernel_power(int ksize, double sigma) {
  const cv::Mat k = cv::getGaussianKernel(ksize, sigma, CV_64F);
  return k.dot(k);
}

// The beam acts on the complex field too, so speckle and noise correlate across azimuths.
void blur_azimuth_circularly(cv::Mat& field, double sigma_azimuths) {
  if (sigma_azimuths <= 0.0) return;
  const int reach = static_cast<int>(std::ceil(3.0 * sigma_azimuths));
  cv::Mat padded;
  cv::copyMakeBorder(field, padded, reach, reach, 0, 0, cv::BORDER_WRAP);
  cv::GaussianBlur(padded, padded, cv::Size(1, 2 * reach + 1), 0, sigma_azimuths,
                   cv::BORDER_CONSTANT);
  padded.rowRange(reach, reach + field.rows).copyTo(field);
}

}  // namespace

int first_encoder_tick(const core::RadarSensor& sensor) {
  return sensor.name == "cir204h" ? 9 : 13;
}

RadarSimulator::RadarSimulator(const SimWorld& world, const core::RadarSensor& sensor,
                               const RadarSimParams& params, uint64_t seed)
    : world_(world), sensor_(sensor), params_(params), seed_(seed) {}

core::PolarScan RadarSimulator::render(int frame, const core::Pose2& pose, double t_s,
                                       int64_t stamp_ns) const {
  if (!core::is_finite(pose)) throw std::invalid_argument("RadarSimulator: non-finite pose");
  const RadarSimParams& p = params_;
  const core::MapInfo& info = world_.info();
  const cv::Mat& materials = world_.materials();
  const int n_az = sensor_.azimuths, bins = sensor_.bins;
  const double res_b = sensor_.range_res_m, max_range = sensor_.max_range_m;
  const double sign = sensor_.azimuth_ccw ? 1.0 : -1.0;  // body angle = sign * azimuth
  base::Random rng(base::stream_seed(seed_, kFrameStream, static_cast<uint64_t>(frame)));

  core::PolarScan scan;
  scan.stamp_ns = stamp_ns;
  scan.range_res_m = res_b;
  scan.azimuth_ccw = sensor_.azimuth_ccw;
  const int tick0 = first_encoder_tick(sensor_);
  const int ticks_per_azimuth = sensor_.encoder_size / n_az;
  for (int a = 0; a < n_az; ++a) {
    scan.azimuths_rad.push_back(
        core::encoder_to_rad(tick0 + ticks_per_azimuth * a, sensor_.encoder_size));
    scan.azimuth_stamps_ns.push_back(stamp_ns + static_cast<int64_t>(a * kSweepS * 1e9 / n_az));
    scan.valid.push_back(1);
  }

  // Trace rays and spread them over the azimuths of the beam.
  const double step = 0.5 * info.res_m;
  const int steps = static_cast<int>(max_range / step);
  std::vector<double> attenuation(steps);
  for (int s = 0; s < steps; ++s)
    attenuation[s] =
        1.0 / (1.0 + std::pow((s + 0.5) * step / p.attenuation_ref_m, p.attenuation_exponent));
  const double tau_structure = std::pow(p.structure_transmission, step / info.res_m);
  const double tau_vegetation = std::pow(p.vegetation_transmission, step / info.res_m);
  const double tau_car = std::pow(p.car_transmission, step / info.res_m);
  const double clutter = db_to_power(p.ground_clutter_db) * step;

  const int subrays = p.subrays_per_azimuth * n_az;
  const double d_az = 2.0 * M_PI / n_az, d_sub = d_az / p.subrays_per_azimuth;
  const double sigma_beam = p.beam_width_deg * M_PI / 180.0 / 2.3548;
  const int reach = static_cast<int>(std::ceil(3.0 * sigma_beam / d_sub));
  std::vector<double> beam(2 * reach + 1);
  double beam_sum = 0.0;
  for (int k = -reach; k <= reach; ++k)
    beam_sum += beam[k + reach] = std::exp(-0.5 * std::pow(k * d_sub / sigma_beam, 2));
  for (double& w : beam) w /= beam_sum;  // an azimuth's weights sum to 1

  const std::vector<CarBox> cars = world_.cars_at(t_s, pose.x, pose.y, max_range + 10.0);
  // A step's range bin is the same on every ray, so rays deposit into a raster of steps first,
  // one contiguous (vectorised) row per azimuth, which is moved to bins once. Each bin holds at
  // most one step when a step (half a map cell) is at least a bin, so then the sums, and bytes,
  // are those of depositing into bins ray by ray; finer maps add one bin's steps in another order.
  std::vector<int> step_bin;
  for (int s = 0; s < steps && static_cast<int>((s + 0.5) * step / res_b) < bins; ++s)
    step_bin.push_back(static_cast<int>((s + 0.5) * step / res_b));
  const int binned_steps = static_cast<int>(step_bin.size());
  cv::Mat by_step = cv::Mat::zeros(n_az, std::max(1, binned_steps), CV_32F);
  std::vector<float> ray_power(steps);
  for (int k = 0; k < subrays; ++k) {
    const double azimuth = scan.azimuths_rad[0] + k * d_sub;
    const double body_angle = sign * azimuth;
    const RayGeometry g = ray_geometry(info, pose, body_angle);
    const double ray_world_angle = pose.theta + body_angle;
    std::vector<std::pair<double, double>> car_spans;
    for (const CarBox& car : cars) {
      double r_in, r_out;
      if (ray_hits_car(pose, body_angle, car, &r_in, &r_out)) car_spans.emplace_back(r_in, r_out);
    }
    double transmitted = 1.0;
    int traced = 0;
    for (; traced < steps && transmitted > 1e-7; ++traced) {
      const int s = traced;
      const double r = (s + 0.5) * step;
      const int col = static_cast<int>(std::floor(g.col0 + r * g.dcol));
      const int row = static_cast<int>(std::floor(g.row0 + r * g.drow));
      uint8_t material = kFree;
      if (col >= 0 && row >= 0 && col < materials.cols && row < materials.rows)
        material = materials.at<uint8_t>(row, col);
      bool in_car = false;
      for (const auto& span : car_spans) in_car |= r >= span.first && r <= span.second;
      double reflect = clutter, tau = 1.0;
      if (in_car) {
        reflect = p.car_reflectivity;
        tau = tau_car;
      } else if (material == kStructure) {
        double facing = 1.0, normal = 0.0;
        if (world_.surface_normal(col, row, &normal)) {
          const double c = std::abs(std::cos(ray_world_angle - normal));
          facing =
              p.incidence_floor + (1.0 - p.incidence_floor) * std::pow(c, p.incidence_exponent);
        }
        reflect = p.structure_reflectivity * facing *
                  std::pow(10.0, 0.1 * p.facet_sigma_db * world_.facet_normal_draw(col, row));
        tau = tau_structure;
      } else if (material == kVegetation) {
        reflect = p.vegetation_reflectivity;
        tau = tau_vegetation;
      }
      ray_power[s] = static_cast<float>(transmitted * reflect * attenuation[s]);
      transmitted *= tau;
    }
    // Azimuth a's beam centre is ray a * S; ray k feeds the azimuths within the beam's reach.
    const int S = p.subrays_per_azimuth;
    const int deposited = std::min(traced, binned_steps);
    for (int a_raw = floor_div(k - reach, S); a_raw * S <= k + reach; ++a_raw) {
      const int w = k - a_raw * S;
      if (w > reach) continue;
      const float weight = static_cast<float>(beam[w + reach]);
      float* out = by_step.ptr<float>(((a_raw % n_az) + n_az) % n_az);
      for (int s = 0; s < deposited; ++s) out[s] += weight * ray_power[s];
    }
  }
  cv::Mat power = cv::Mat::zeros(n_az, bins, CV_32F);
  for (int a = 0; a < n_az; ++a) {
    const float* in = by_step.ptr<float>(a);
    float* out = power.ptr<float>(a);
    for (int s = 0; s < binned_steps; ++s) out[step_bin[s]] += in[s];
  }

  add_azimuth_pedestal(
      power, db_to_power(p.azimuth_sidelobe_db),
      static_cast<int>(std::lround(p.azimuth_sidelobe_halfwidth_deg * M_PI / 180.0 / d_az)));

  // Multipath: each azimuth's returns again, weaker and further out.
  const double ghost = db_to_power(p.ghost_db);
  std::vector<float> copy(bins);
  for (int a = 0; a < n_az; ++a) {
    const int shift =
        static_cast<int>(rng.uniform(p.ghost_extra_range_min_m, p.ghost_extra_range_max_m) / res_b);
    float* row = power.ptr<float>(a);
    std::copy(row, row + bins, copy.begin());
    for (int j = 0; j + shift < bins; ++j) row[j + shift] += static_cast<float>(ghost * copy[j]);
  }

  // Radial streaks behind strong returns and random interference, speckled like the rest.
  const double streak_threshold = db_to_power(p.streak_threshold_db);
  for (int a = 0; a < n_az; ++a) {
    double peak = 0.0;
    cv::minMaxLoc(power.row(a), nullptr, &peak);
    double raise = peak > streak_threshold ? db_to_power(p.streak_db) * peak : 0.0;
    if (rng.uniform() < p.interference_streak_prob)
      raise += db_to_power(p.interference_streak_db) * rng.exponential();
    if (raise > 0.0) power.row(a) += raise;
  }

  // Speckle and thermal noise as one complex field, then the range PSF.
  cv::Mat re, im;
  detail::draw_speckle_field(power, db_to_power(p.noise_floor_db), p.speckle_looks,
                             p.speckle_kernel, rng, &re, &im);
  const double sigma_bins = p.range_psf_sigma_m / res_b;
  const int ksize = 2 * static_cast<int>(std::ceil(3.0 * sigma_bins)) + 1;
  const double sigma_az = p.azimuth_psf_sigma_deg * M_PI / 180.0 / d_az;
  for (cv::Mat* field : {&re, &im}) {
    cv::GaussianBlur(*field, *field, cv::Size(ksize, 1), sigma_bins, 0, cv::BORDER_REFLECT);
    blur_azimuth_circularly(*field, sigma_az);
  }
  // Normalised to keep the power of diffuse returns and noise (sum of squared weights 1).
  const double kept =
      kernel_power(ksize, sigma_bins) *
      (sigma_az > 0.0 ? kernel_power(2 * static_cast<int>(std::ceil(3.0 * sigma_az)) + 1, sigma_az)
                      : 1.0);
  cv::Mat received = (re.mul(re) + im.mul(im)) / kept;

  // The sidelobe kernel sums to range_sidelobe_db (its two tails together), whatever the decay.
  const double decay = std::exp(-res_b / p.range_sidelobe_decay_m);
  add_range_sidelobes(received, 0.5 * db_to_power(p.range_sidelobe_db) * (1.0 - decay), decay);
  if (std::getenv("RALL_SIM_DEBUG")) {
    double a, b, c, d;
    cv::minMaxLoc(power, &a, &b);
    cv::minMaxLoc(received, &c, &d);
    std::fprintf(stderr, "sim debug: power %g..%g received %g..%g nan %d\n", a, b, c, d,
                 cv::countNonZero(received != received));
  }
  const double gain = std::pow(10.0, p.gain_db / 20.0);
  const detail::Quantiser quantise(p.saturation_level);
  scan.intensities = cv::Mat(n_az, bins, CV_8UC1);
  for (int a = 0; a < n_az; ++a) {
    const float* in = received.ptr<float>(a);
    uint8_t* out = scan.intensities.ptr<uint8_t>(a);
    for (int j = 0; j < bins; ++j) out[j] = quantise(std::sqrt(in[j]) * gain);
  }
  return scan;
}

core::PolarScan render_map_as_radar(const cv::Mat& map, const core::MapInfo& info,
                                    const core::RadarSensor& sensor, const core::Pose2& pose) {
  core::PolarScan scan;
  scan.range_res_m = sensor.range_res_m;
  scan.azimuth_ccw = sensor.azimuth_ccw;
  scan.intensities = cv::Mat::zeros(sensor.azimuths, sensor.bins, CV_8UC1);
  const double sign = sensor.azimuth_ccw ? 1.0 : -1.0;
  const int tick0 = first_encoder_tick(sensor);
  for (int a = 0; a < sensor.azimuths; ++a) {
    const double azimuth = core::encoder_to_rad(tick0 + sensor.encoder_size / sensor.azimuths * a,
                                                sensor.encoder_size);
    scan.azimuths_rad.push_back(azimuth);
    scan.valid.push_back(1);
    const RayGeometry g = ray_geometry(info, pose, sign * azimuth);
    uint8_t* out = scan.intensities.ptr<uint8_t>(a);
    for (int j = 0; j < sensor.bins; ++j) {
      const double r = (j + 0.5) * sensor.range_res_m;
      const int col = static_cast<int>(std::floor(g.col0 + r * g.dcol));
      const int row = static_cast<int>(std::floor(g.row0 + r * g.drow));
      if (col >= 0 && row >= 0 && col < map.cols && row < map.rows && map.at<uint8_t>(row, col) > 0)
        out[j] = 255;
    }
  }
  return scan;
}

}  // namespace rall::sim
