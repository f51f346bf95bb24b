#pragma once
// Summary statistics with NumPy's conventions (median of an even count averages the middle two,
// std is the population deviation), so figures match the Python reference tools.
#include <vector>

namespace rall::metrics {

double mean_of(const std::vector<double>& values);
double median_of(std::vector<double> values);
double std_of(const std::vector<double>& values);  // population (ddof = 0)
double rmse_of(const std::vector<double>& values);

}  // namespace rall::metrics
