#pragma once
// A lidar sweep from explicit sensor-frame points, for the lidar reader and map builder tests.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "rall/datasets/lidar_cloud_io.hpp"

namespace rall::test {

// Point i gets intensity i, so tests can tell the points apart.
inline datasets::LidarCloud cloud_of(const std::vector<Eigen::Vector3d>& points) {
  datasets::LidarCloud cloud;
  cloud.points.resize(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    cloud.points.col(static_cast<Eigen::Index>(i)) = points[i].cast<float>();
    cloud.intensities.push_back(static_cast<float>(i));
  }
  return cloud;
}

}  // namespace rall::test
