#include "speckle_field.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace rall::sim::detail {

namespace {

double gamma_draw(base::Random& rng, double shape) {  // Marsaglia and Tsang, shape >= 1
  const double d = shape - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    double x, v;
    do {
      x = rng.normal();
      v = 1.0 + c * x;
    } while (v <= 0.0);
    v = v * v * v;
    const double u = rng.uniform();
    if (std::log(1.0 - u) < 0.5 * x * x + d - d * v + d * std::log(v)) return d * v;
  }
}

// Per bin in double through libm: sincos and log were half of a frame's time.
void reference_row(const float* pw, int bins, double noise, double looks, base::Random& rng,
                   float* re, float* im) {
  for (int j = 0; j < bins; ++j) {
    double signal = pw[j];
    if (looks != 1.0) signal *= gamma_draw(rng, looks) / looks;
    const double sigma = std::sqrt(0.5 * (signal + noise));
    const double radius = std::sqrt(-2.0 * std::log(1.0 - rng.uniform()));
    const double phase = 2.0 * M_PI * rng.uniform();
    re[j] = static_cast<float>(sigma * radius * std::cos(phase));
    im[j] = static_cast<float>(sigma * radius * std::sin(phase));
  }
}

// A whole row at once in float through Eigen's vectorised log, sin and cos. One 64-bit draw
// gives both 24-bit uniforms: u1 in (0, 1] caps the radius at sqrt(2 ln 2^24) = 5.8, which a
// Rayleigh draw exceeds with probability 2^-24.
class VectorisedRows {
 public:
  explicit VectorisedRows(int bins) : u1_(bins), angle_(bins), signal_(bins), amplitude_(bins) {}

  void row(const float* pw, int bins, double noise, double looks, base::Random& rng, float* re,
           float* im) {
    constexpr float kUnit = 0x1.0p-24f, kTwoPi = 6.2831853f;
    for (int j = 0; j < bins; ++j) {
      const uint64_t x = rng.next();
      u1_[j] = static_cast<float>((x >> 40) + 1) * kUnit;
      angle_[j] = (static_cast<float>(x & 0xFFFFFF) * kUnit - 0.5f) * kTwoPi;  // [-pi, pi)
    }
    const Eigen::Map<const Eigen::ArrayXf> power(pw, bins);
    if (looks != 1.0) {
      for (int j = 0; j < bins; ++j)
        signal_[j] = static_cast<float>(pw[j] * (gamma_draw(rng, looks) / looks));
    } else {
      signal_ = power;
    }
    // sqrt((signal + noise) / 2) * sqrt(-2 ln u1), with one square root.
    amplitude_ = ((signal_ + static_cast<float>(noise)) * -u1_.log()).sqrt();
    Eigen::Map<Eigen::ArrayXf>(re, bins) = amplitude_ * angle_.cos();
    Eigen::Map<Eigen::ArrayXf>(im, bins) = amplitude_ * angle_.sin();
  }

 private:
  Eigen::ArrayXf u1_, angle_, signal_, amplitude_;
};

}  // namespace

void draw_speckle_field(const cv::Mat& power, double noise_power, double looks,
                        SpeckleKernel kernel, base::Random& rng, cv::Mat* re, cv::Mat* im) {
  const int rows = power.rows, bins = power.cols;
  re->create(rows, bins, CV_32F);
  im->create(rows, bins, CV_32F);
  VectorisedRows vectorised(kernel == SpeckleKernel::kVectorised ? bins : 0);
  for (int a = 0; a < rows; ++a) {
    const float* pw = power.ptr<float>(a);
    if (kernel == SpeckleKernel::kVectorised)
      vectorised.row(pw, bins, noise_power, looks, rng, re->ptr<float>(a), im->ptr<float>(a));
    else
      reference_row(pw, bins, noise_power, looks, rng, re->ptr<float>(a), im->ptr<float>(a));
  }
}

}  // namespace rall::sim::detail
