#pragma once
// From the city frame to the world frame and the map's pixels: the lidar BEV map as a mapping
// drive would leave it (thin walls, more of the street-facing ones; speckled vegetation; car
// outlines; poles; isolated returns) and the class masks.
#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "world_layout.hpp"

namespace rall::sim::world {

// world = R(phi) (city - origin): the origin is the first GT pose, phi the grid's rotation.
struct CityFrame {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double phi_rad = 0.0;

  Eigen::Vector2d to_world(const Eigen::Vector2d& c) const;
  Eigen::Vector2d to_city(const Eigen::Vector2d& w) const;
};

// A map whose image holds the whole city plus margin_m all round, a and d whole pixels.
core::MapInfo map_info_for(const CityFrame& frame, double size_m, double res_m, double margin_m);

struct Layers {
  cv::Mat map, vegetation, parked_cars;  // CV_8UC1, 0 / 255
};

Layers render_city(const CityLayout& city, const CityFrame& frame, const core::MapInfo& info,
                   const WorldParams& params);

}  // namespace rall::sim::world
