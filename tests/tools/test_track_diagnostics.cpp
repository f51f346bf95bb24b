// recovery_summary (tools/commands/track_diagnostics.hpp): a false trip is a recovery declared
// while the error was under 2 m, and a recovery that searched on the frame it was declared has
// replaced that frame's estimate, so its error when declared is the one before the search.
#include <gtest/gtest.h>

#include "commands/track_diagnostics.hpp"

using rall::core::Pose2;

TEST(RecoverySummary, TheErrorWhenDeclaredIsTheEstimateBeforeTheSearch) {
  rall::core::TrackRecord r;
  r.gt.assign(6, Pose2{0.0, 0.0, 0.0});
  r.estimates.assign(6, Pose2{0.5, 0.0, 0.0});
  r.estimates[2] = {20.0, 0.0, 0.0};  // frame 12: the search jumped away on the declared frame
  r.estimates[3] = {3.0, 0.0, 0.0};   // frame 13: lost by 3 m when declared
  rall::core::RecoveryEvent same_frame;
  same_frame.declared_frame = same_frame.frame = 12;
  same_frame.before = {0.5, 0.0, 0.0};
  same_frame.after = {20.0, 0.0, 0.0};
  rall::core::RecoveryEvent later;
  later.declared_frame = 13;
  later.frame = 15;
  later.before = {3.0, 0.0, 0.0};
  later.after = {0.2, 0.0, 0.0};
  r.recoveries = {same_frame, later};
  const nlohmann::json j = rall::tools::recovery_summary(r, 10, true);
  ASSERT_EQ(j.at("events").size(), 2u);
  EXPECT_DOUBLE_EQ(j["events"][0]["error_declared_m"].get<double>(), 0.5);
  EXPECT_TRUE(j["events"][0]["false_trip"].get<bool>());
  EXPECT_DOUBLE_EQ(j["events"][0]["error_after_m"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(j["events"][1]["error_declared_m"].get<double>(), 3.0);
  EXPECT_FALSE(j["events"][1]["false_trip"].get<bool>());
  EXPECT_EQ(j["false_trips"].get<int>(), 1);
}
