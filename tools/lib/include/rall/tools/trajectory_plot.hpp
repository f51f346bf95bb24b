#pragma once
// A top-down picture of trajectories (metres, x up like the maps, y left), written as PNG.
#include <filesystem>
#include <string>
#include <vector>

#include "rall/metrics/trajectory.hpp"

namespace rall::tools {

struct PlotSeries {
  std::string label;
  const metrics::Trajectory* trajectory;
  int bgr[3];
};

void plot_trajectories(const std::filesystem::path& png, const std::vector<PlotSeries>& series,
                       const std::string& title, int size_px = 900);

}  // namespace rall::tools
