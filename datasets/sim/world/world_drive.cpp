// The speed profile along the loop and the poses at the frame times.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "world_drive.hpp"
#include "world_random.hpp"

namespace rall::sim::world {

namespace {

constexpr double kSampleM = 0.5;    // profile resolution along the path
constexpr double kSmoothM = 4.0;    // half-width of the moving average (applied twice)
constexpr double kCruiseLo = 0.45;  // straights cruise at speed_min + [kCruiseLo, 1] * range

// Speeds at s_i = i * ds (periodic); linear in s between samples.
class Profile {
 public:
  Profile(const WorldParams& p, const LoopPath& path) : p_(p) {
    n_ = std::max<std::size_t>(64, static_cast<std::size_t>(std::ceil(path.length() / kSampleM)));
    ds_ = path.length() / static_cast<double>(n_);
    Rng rng(p.seed, Stream::kSpeed);
    std::vector<double> cruise;
    for (std::size_t k = 0; k < path.segments().size(); ++k)
      cruise.push_back(rng.uniform(kCruiseLo, 1.0));
    cruise_.resize(n_);
    cap_.resize(n_);
    const double range = p.speed_max_m_per_s - p.speed_min_m_per_s;
    for (std::size_t i = 0; i < n_; ++i) {
      const double s = static_cast<double>(i) * ds_;
      double kappa = 0.0;
      for (double off : {-ds_, -0.5 * ds_, 0.0, 0.5 * ds_, ds_})
        kappa = std::max(kappa, std::abs(path.at(s + off).curvature_per_m));
      const double corner = kappa > 0.0 ? std::sqrt(p.lateral_accel_max_m_per_s2 / kappa) : 1e9;
      cap_[i] = std::clamp(corner, p.speed_min_m_per_s, p.speed_max_m_per_s);
      cruise_[i] = p.speed_min_m_per_s + range * cruise[path.at(s).segment];
    }
  }

  std::size_t size() const { return n_; }
  double ds() const { return ds_; }

  // The profile with every straight's cruise speed scaled by `scale` (clamped to the bounds).
  std::vector<double> speeds(double scale) const {
    std::vector<double> v(n_);
    for (std::size_t i = 0; i < n_; ++i)
      v[i] = std::min(cap_[i],
                      std::clamp(scale * cruise_[i], p_.speed_min_m_per_s, p_.speed_max_m_per_s));
    const double two_a_ds = 2.0 * p_.accel_max_m_per_s2 * ds_;
    for (std::size_t k = 1; k <= 2 * n_; ++k) {  // accelerating out of the slow parts
      const std::size_t i = k % n_, prev = (k - 1) % n_;
      v[i] = std::min(v[i], std::sqrt(v[prev] * v[prev] + two_a_ds));
    }
    for (std::size_t k = 2 * n_; k-- > 0;) {  // braking into them
      const std::size_t i = k % n_, after = (k + 1) % n_;
      v[i] = std::min(v[i], std::sqrt(v[after] * v[after] + two_a_ds));
    }
    const std::size_t h = static_cast<std::size_t>(std::round(kSmoothM / ds_));
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<double> out(n_);
      double sum = 0.0;
      for (std::size_t k = 0; k <= 2 * h; ++k) sum += v[(k + n_ - h % n_) % n_];
      for (std::size_t i = 0; i < n_; ++i) {
        out[i] = sum / static_cast<double>(2 * h + 1);
        sum += v[(i + h + 1) % n_] - v[(i + n_ - h % n_) % n_];
      }
      v = out;
    }
    return v;
  }

  // Time to cover [i ds, (i + 1) ds] at speeds linear in s; and the position after tau in it.
  double interval_time(double v0, double v1) const {
    const double g = (v1 - v0) / ds_;
    return std::abs(g) < 1e-12 ? ds_ / v0 : std::log(v1 / v0) / g;
  }
  double distance_after(double v0, double v1, double tau) const {
    const double g = (v1 - v0) / ds_;
    const double d = std::abs(g) < 1e-12 ? v0 * tau : v0 * std::expm1(g * tau) / g;
    return std::clamp(d, 0.0, ds_);
  }

  double lap_time(const std::vector<double>& v) const {
    double t = 0.0;
    for (std::size_t i = 0; i < n_; ++i) t += interval_time(v[i], v[(i + 1) % n_]);
    return t;
  }

 private:
  const WorldParams& p_;
  std::size_t n_ = 0;
  double ds_ = 0.0;
  std::vector<double> cruise_, cap_;
};

double max_scale(const WorldParams& p) {  // every straight at speed_max
  return p.speed_max_m_per_s / p.speed_min_m_per_s + 1.0;
}

}  // namespace

double typical_speed_m_per_s(const WorldParams& p) {
  return p.speed_min_m_per_s + 0.35 * (p.speed_max_m_per_s - p.speed_min_m_per_s);
}

LapTimes lap_time_range(const WorldParams& p, const LoopPath& path) {
  const Profile profile(p, path);
  return {profile.lap_time(profile.speeds(max_scale(p))), profile.lap_time(profile.speeds(0.0))};
}

Drive drive_loop(const WorldParams& p, const LoopPath& path) {
  const Profile profile(p, path);
  const double dt = 1.0 / p.rate_hz;
  const double lap_s = static_cast<double>(p.frames) * dt / p.laps;
  double lo = 0.0, hi = max_scale(p);
  const double slowest = profile.lap_time(profile.speeds(lo));
  const double fastest = profile.lap_time(profile.speeds(hi));
  if (lap_s > slowest * (1 + 1e-9) || lap_s < fastest * (1 - 1e-9)) {
    std::ostringstream msg;
    msg << "world: " << p.frames << " frames at " << p.rate_hz << " Hz make " << p.laps
        << " lap(s) of " << lap_s << " s each, but the " << path.length()
        << " m loop takes between " << fastest << " and " << slowest
        << " s within speed_min_m_per_s " << p.speed_min_m_per_s << " and speed_max_m_per_s "
        << p.speed_max_m_per_s << " (change frames, laps or world_size_m)";
    throw std::invalid_argument(msg.str());
  }
  for (int it = 0; it < 100 && hi - lo > 1e-13; ++it) {  // lap time falls as the scale grows
    const double mid = 0.5 * (lo + hi);
    (profile.lap_time(profile.speeds(mid)) > lap_s ? lo : hi) = mid;
  }
  const std::vector<double> v = profile.speeds(0.5 * (lo + hi));
  std::vector<double> t_at(profile.size() + 1, 0.0);
  for (std::size_t i = 0; i < profile.size(); ++i)
    t_at[i + 1] = t_at[i] + profile.interval_time(v[i], v[(i + 1) % profile.size()]);
  const double lap = t_at.back();

  Drive drive;
  for (int k = 0; k < p.frames; ++k) {
    const double t = static_cast<double>(k) * dt;
    double in_lap = t - std::floor(t / lap) * lap;
    if (in_lap >= lap) in_lap = 0.0;
    const std::size_t i = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(t_at.begin(), t_at.end(), in_lap) -
                                 t_at.begin()) -
            1,
        profile.size() - 1);
    const double v0 = v[i], v1 = v[(i + 1) % profile.size()];
    const double d = profile.distance_after(v0, v1, in_lap - t_at[i]);
    drive.poses.push_back(path.at(static_cast<double>(i) * profile.ds() + d));
    drive.speed_m_per_s.push_back(v0 + (v1 - v0) * d / profile.ds());
  }
  return drive;
}

}  // namespace rall::sim::world
