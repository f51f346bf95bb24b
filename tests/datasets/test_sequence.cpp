// Simulated sequences in the real layouts, read back by the real adapters through
// sequence.json; on-demand rendering gives the written bytes; sequence.json is strict.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rall/base/input_error.hpp"
#include "rall/core/png_write.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/datasets/sequence.hpp"
#include "rall/datasets/simulated_sequence.hpp"
#include "shared_data.hpp"
#include "sim_fixture.hpp"

namespace {

using namespace rall;
namespace fs = std::filesystem;

datasets::SimulationRequest request(const test::SimFixture& f, const std::string& layout) {
  datasets::SimulationRequest r;
  r.name = "fixture-" + layout;
  r.map_json = f.map_json;
  r.route = f.route;
  for (std::size_t i = 1; i < f.route.size(); ++i)
    r.odometry.push_back(core::between(f.route[i - 1], f.route[i]));
  r.sensor = layout == "robotcar" ? core::cts350x() : core::cir204h();
  r.layout = layout == "robotcar" ? datasets::SequenceLayout::kRobotCar
                                  : datasets::SequenceLayout::kMulRan;
  r.first = 2;
  r.end = 6;
  r.seed = 21;
  r.threads = 2;
  return r;
}

class SimulatedSequence : public ::testing::TestWithParam<std::string> {};

TEST_P(SimulatedSequence, WrittenInTheRealLayoutAndReadBack) {
  const std::string layout = GetParam();
  const fs::path root = fs::temp_directory_path() / ("rall_seq_" + layout);
  fs::remove_all(root);
  const auto f = test::make_sim_fixture(root / "world");
  auto r = request(f, layout);
  if (layout == "robotcar") {  // a world with vegetation: the box is a hedge
    cv::Mat vegetation = cv::Mat::zeros(f.map.size(), CV_8UC1);
    const Eigen::Vector2i lo = core::world_to_cell(f.info, 44, 24),
                          hi = core::world_to_cell(f.info, 36, 16);
    vegetation(cv::Rect(cv::Point(lo.x(), lo.y()), cv::Point(hi.x() + 1, hi.y() + 1))) = 255;
    core::write_png_atomically(root / "vegetation.png", vegetation);
    r.vegetation_png = root / "vegetation.png";
  }
  const auto summary = datasets::write_simulated_sequence(r, root / "seq");
  EXPECT_EQ(summary.rendered, 4);

  const datasets::Sequence s = datasets::Sequence::open(root / "seq");
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s.description().radar_source, datasets::RadarSource::kSimulated);
  EXPECT_EQ(datasets::name_of(s.description().layout), layout);
  EXPECT_EQ(s.description().sim_vegetation.empty(), layout != "robotcar");
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(s.frame(i).gt.x, f.route[2 + i].x, 1e-5) << i;
    EXPECT_NEAR(s.frame(i).gt.y, f.route[2 + i].y, 1e-5) << i;
    EXPECT_NEAR(s.frame(i).gt.theta, f.route[2 + i].theta, 1e-6) << i;
  }
  ASSERT_EQ(s.odometry().size(), 3u);
  EXPECT_NEAR(s.odometry()[0].x, 2.0, 1e-6);
  EXPECT_NEAR(s.duration_s(), 0.75, 1e-6);
  EXPECT_NEAR(s.length_m(), 6.0, 1e-4);

  // The file of frame 1 equals an on-demand render of it, once the file is gone.
  const core::PolarScan written = s.scan(1);
  EXPECT_EQ(written.bin_count(), r.sensor.bins);
  fs::remove(s.frame(1).radar_file);
  const core::PolarScan rendered = s.scan(1);
  EXPECT_EQ(cv::norm(written.intensities, rendered.intensities, cv::NORM_INF), 0.0);
  EXPECT_EQ(written.azimuths_rad, rendered.azimuths_rad);
  EXPECT_EQ(written.stamp_ns, rendered.stamp_ns);

  // Resuming writes only what is missing; a sub-span renders the same bytes for its frames.
  EXPECT_EQ(datasets::write_simulated_sequence(r, root / "seq").rendered, 1);
  auto part = r;
  part.first = 3;
  part.end = 5;
  datasets::write_simulated_sequence(part, root / "part");
  const datasets::Sequence p = datasets::Sequence::open(root / "part");
  EXPECT_EQ(cv::norm(p.scan(0).intensities, s.scan(1).intensities, cv::NORM_INF), 0.0);

  // --describe-only: no frame written, yet every frame opens and renders the same bytes.
  auto described = r;
  described.render_frames = false;
  EXPECT_EQ(datasets::write_simulated_sequence(described, root / "described").rendered, 0);
  const datasets::Sequence d = datasets::Sequence::open(root / "described");
  ASSERT_EQ(d.size(), 4u);
  EXPECT_FALSE(fs::exists(d.frame(2).radar_file));
  EXPECT_NEAR(d.frame(2).gt.x, s.frame(2).gt.x, 1e-9);
  EXPECT_EQ(cv::norm(d.scan(2).intensities, s.scan(2).intensities, cv::NORM_INF), 0.0);

  // sequence.json names the map relative to its folder, so the tree copied elsewhere (and the
  // original gone) still opens and renders the same bytes.
  std::ifstream described_json(root / "described/sequence.json");
  const nlohmann::json j = nlohmann::json::parse(described_json);
  EXPECT_EQ(j.at("map"), "../world/map.json");
  if (layout == "robotcar") {
    EXPECT_EQ(j.at("sim_vegetation"), "../vegetation.png");
  }
  const cv::Mat frame2 = s.scan(2).intensities.clone();
  const fs::path moved = fs::temp_directory_path() / ("rall_seq_moved_" + layout);
  fs::remove_all(moved);
  fs::copy(root, moved, fs::copy_options::recursive);
  fs::remove_all(root);
  const datasets::Sequence m = datasets::Sequence::open(moved / "described");
  EXPECT_EQ(cv::norm(m.scan(2).intensities, frame2, cv::NORM_INF), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Layouts, SimulatedSequence, ::testing::Values("robotcar", "mulran"));

// An independent reading of the RobotCar bytes against the published row layout.
TEST(SimulatedSequence, RobotCarRowsFollowThePublishedLayout) {
  const fs::path root = fs::temp_directory_path() / "rall_seq_bytes";
  fs::remove_all(root);
  const auto f = test::make_sim_fixture(root / "world");
  datasets::write_simulated_sequence(request(f, "robotcar"), root / "seq");
  std::ifstream stamps(root / "seq/radar.timestamps");
  long long first_us = 0;
  int flag = 0;
  stamps >> first_us >> flag;
  EXPECT_EQ(flag, 1);
  const cv::Mat raw = cv::imread(
      (root / "seq/radar" / (std::to_string(first_us) + ".png")).string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_8UC1);
  ASSERT_EQ(raw.cols, 11 + 3768);
  ASSERT_EQ(raw.rows, 400);
  for (int row : {0, 1, 399}) {
    const uint8_t* b = raw.ptr<uint8_t>(row);
    long long us = 0;
    for (int k = 7; k >= 0; --k) us = (us << 8) | b[k];
    EXPECT_EQ(us, first_us + row * 625) << row;  // 0.25 s / 400 azimuths
    EXPECT_EQ(b[8] | (b[9] << 8), 13 + 14 * row) << row;
    EXPECT_EQ(b[10], 255);
  }
}

// A simulated MulRan sequence: files named by the last azimuth, frames stamped and GT rows
// written at the sweeps' middles; rows at the old instant (the last azimuth) are refused.
TEST(SimulatedSequence, MulRanFramesStandAtMidSweep) {
  const fs::path root = fs::temp_directory_path() / "rall_seq_mulran_mid_sweep";
  fs::remove_all(root);
  const auto f = test::make_sim_fixture(root / "world");
  datasets::write_simulated_sequence(request(f, "mulran"), root / "seq");
  const datasets::Sequence s = datasets::Sequence::open(root / "seq");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const int64_t named = std::stoll(s.frame(i).radar_file.stem().string());
    EXPECT_EQ(s.frame(i).stamp_ns, named - 124'375'000) << i;  // P/2 - 399/400 P
  }

  std::ifstream in(root / "seq/global_pose.csv");
  std::string rows, line;
  while (std::getline(in, line)) {
    const std::size_t comma = line.find(',');
    rows +=
        std::to_string(std::stoll(line.substr(0, comma)) + 124'375'000) + line.substr(comma) + "\n";
  }
  in.close();
  std::ofstream(root / "seq/global_pose.csv") << rows;
  try {
    datasets::Sequence::open(root / "seq");
    ADD_FAILURE() << "rows at the last azimuth opened";
  } catch (const base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("global_pose.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("simulate it again"), std::string::npos) << e.what();
  }
}

// The real RobotCar sample through the same Sequence, its sequence.json kept outside the
// read-only download.
TEST(RealSequence, RobotCarSampleOpensThroughSequenceJson) {
  RALL_REQUIRE_SHARED_DATA(sample, "robotcar-sample");
  const fs::path dir = fs::temp_directory_path() / "rall_seq_real_robotcar";
  fs::remove_all(dir);
  const auto f = test::make_sim_fixture(dir / "world");
  datasets::SequenceDescription d = datasets::describe_real_sequence(
      sample, datasets::SequenceLayout::kRobotCar, f.map_json.string(), "sample");
  d.gt_to_map = {10.0, 5.0, 0.5};
  datasets::write_sequence_json(dir / "sequence.json", d);
  const datasets::Sequence s = datasets::Sequence::open(dir);
  ASSERT_EQ(s.size(), 11u);
  EXPECT_EQ(s.description().radar_source, datasets::RadarSource::kReal);
  // The frame's stamp is its sweep's middle: the scan's name (its first azimuth) + 125 ms.
  EXPECT_EQ(s.frame(0).stamp_ns, 1547131046353776LL * 1000 + 125'000'000);
  EXPECT_NEAR(s.frame(0).gt.x, 10.0, 1e-12);
  EXPECT_NEAR(s.frame(0).gt.theta, 0.5, 1e-12);
  // 19.4 m in ten 0.25 s steps on the sample, along the start heading.
  EXPECT_NEAR(s.length_m(), 19.4, 0.1);
  const double heading =
      std::atan2(s.frame(10).gt.y - s.frame(0).gt.y, s.frame(10).gt.x - s.frame(0).gt.x);
  EXPECT_NEAR(heading, 0.5, 0.2);
  const core::PolarScan scan = s.scan(3);
  EXPECT_EQ(scan.bin_count(), 3768);
  // The scan keeps the stamp it is named by; the frame's is half a revolution later and lies
  // within 3 ms of the middle of the scan's own azimuth stamps.
  EXPECT_EQ(scan.stamp_ns, scan.azimuth_stamps_ns.front());
  EXPECT_EQ(s.frame(3).stamp_ns, scan.azimuth_stamps_ns.front() + 125'000'000);
  const int64_t middle = (scan.azimuth_stamps_ns.front() + scan.azimuth_stamps_ns.back()) / 2;
  EXPECT_NEAR(static_cast<double>(s.frame(3).stamp_ns - middle), 0.0, 3e6);
}

// The release layout: GT lines and the release's pre-rendered cartesian images <i+1>.png.
TEST(RealSequence, ReleaseLayoutReadsGtLinesAndCartesianImages) {
  RALL_REQUIRE_SHARED_DATA(release, "rall-official");
  const fs::path dir = fs::temp_directory_path() / "rall_seq_release";
  fs::remove_all(dir);
  fs::create_directories(dir / "cart");
  for (int i : {1, 2}) {
    cv::Mat image(64, 64, CV_8UC1, cv::Scalar(10 * i));
    core::write_png_atomically(dir / "cart" / (std::to_string(i) + ".png"), image);
  }
  const auto f = test::make_sim_fixture(dir / "world");
  datasets::SequenceDescription d = datasets::describe_release_sequence(
      release, "Oxford-02", f.map_json.string(), (dir / "cart").string());
  EXPECT_EQ(d.sensor, "cts350x");
  datasets::write_sequence_json(dir / "sequence.json", d);
  const datasets::Sequence s = datasets::Sequence::open(dir);
  const auto gt = datasets::read_pose2_file(release / "gt_poses/RobotCar/pose_xy_02.txt");
  ASSERT_GT(s.size(), 8000u);
  EXPECT_LE(s.size(), gt.size());
  EXPECT_EQ(s.odometry().size(), s.size() - 1);
  EXPECT_NEAR(s.frame(5).gt.x, gt[5].x, 1e-12);
  EXPECT_NEAR(s.frame(5).gt.theta, gt[5].theta, 1e-12);
  datasets::CartesianGrid grid;
  grid.size_px = 64;
  EXPECT_EQ(s.cartesian(1, grid).at<uint8_t>(3, 3), 20);  // frame 1 is 2.png
  grid.size_px = 128;
  EXPECT_THROW(s.cartesian(1, grid), base::InputError);
  EXPECT_THROW(s.cartesian(2, grid), base::InputError);  // 3.png is missing
  EXPECT_THROW(s.scan(0), std::invalid_argument);
}

TEST(SequenceJson, StrictAboutKeysAndSimulatedProvenance) {
  datasets::SequenceDescription d;
  d.name = "x";
  d.map = "map.json";
  d.gt_file = "gt.txt";
  d.gt_format = datasets::GtFormat::kRall;
  d.num_frames = 3;
  nlohmann::json j = datasets::to_json(d);
  EXPECT_NO_THROW(datasets::sequence_description_from_json(j, "t.json"));
  auto with = [&](const std::string& key, const nlohmann::json& value) {
    nlohmann::json k = j;
    k[key] = value;
    return k;
  };
  auto message = [](const nlohmann::json& bad) {
    try {
      datasets::sequence_description_from_json(bad, "t.json");
    } catch (const base::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(with("frist_frame", 1)).find("frist_frame"), std::string::npos);
  EXPECT_NE(message(with("layout", "kitti")).find("layout"), std::string::npos);
  EXPECT_NE(message(with("radar_source", "simulated")).find("sim_seed"), std::string::npos);
  EXPECT_NE(message(with("sim_seed", 3)).find("real data"), std::string::npos);
  nlohmann::json missing = j;
  missing.erase("gt_file");
  EXPECT_NE(message(missing).find("gt_file"), std::string::npos);
  EXPECT_THROW(datasets::Sequence::open(fs::temp_directory_path() / "rall_no_such_sequence"),
               base::InputError);
}

}  // namespace
