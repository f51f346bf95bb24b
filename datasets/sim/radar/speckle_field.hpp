#pragma once
// Speckle and thermal noise as one circular complex Gaussian field: bin (a, j) is
// sqrt((power + noise) / 2) * (g1 + i g2) with independent standard normals, after scaling the
// power by a Gamma(looks) / looks draw when looks != 1 (1: fully developed speckle).
#include <opencv2/core.hpp>

#include "rall/base/random.hpp"
#include "rall/sim/sim_params.hpp"

namespace rall::sim::detail {

// re, im: CV_32F of power's size. Draws from `rng` in row order; the two kernels draw
// differently, so they give different bytes with the same distribution.
void draw_speckle_field(const cv::Mat& power, double noise_power, double looks,
                        SpeckleKernel kernel, base::Random& rng, cv::Mat* re, cv::Mat* im);

}  // namespace rall::sim::detail
