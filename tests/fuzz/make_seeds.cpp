// Writes small seed PNGs for fuzz_radar_png: 8-bit gray (the fast path), a RobotCar-shaped
// scan of few bins, 16-bit gray and colour (the OpenCV path); with a second folder, a small
// track checkpoint (CBOR) for fuzz_json_files. Usage: fuzz_make_seeds PNG_DIR [JSON_DIR].
#include <filesystem>
#include <iostream>

#include <opencv2/core.hpp>

#include "rall/core/png_write.hpp"
#include "rall/core/tracking/track_checkpoint.hpp"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::cerr << "usage: fuzz_make_seeds PNG_DIR [JSON_DIR]\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  cv::RNG rng(1);
  cv::Mat gray(9, 23, CV_8UC1), scan(4, 11 + 8, CV_8UC1), gray16(5, 7, CV_16UC1),
      colour(4, 6, CV_8UC3);
  for (cv::Mat* m : {&gray, &scan, &gray16, &colour}) rng.fill(*m, cv::RNG::UNIFORM, 0, 255);
  rall::core::write_png_atomically(dir / "gray8.png", gray);
  rall::core::write_png_atomically(dir / "scan.png", scan);
  rall::core::write_png_atomically(dir / "gray16.png", gray16);
  rall::core::write_png_atomically(dir / "colour.png", colour);
  if (argc == 3) {
    rall::core::TrackCheckpoint c;
    c.next_frame = 2;
    c.record.estimates = c.record.gt = {{1.0, 2.0, 0.1}, {1.5, 2.25, -0.1}};
    c.record.covariances = {Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity() * 0.5};
    c.record.timings.resize(2);
    c.record.nis = {0.7};
    c.tracker = {{"filter", "kf"}};
    c.run = {{"frames", {0, 9}}};
    rall::core::write_track_checkpoint(std::filesystem::path(argv[2]) / "track_checkpoint.cbor", c);
  }
  return 0;
}
