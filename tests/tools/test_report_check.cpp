#include <gtest/gtest.h>

#include "rall/tools/report_check.hpp"

using namespace rall::tools;
using nlohmann::json;

namespace {

json baseline() {
  return json::parse(R"({"rows": {"Oxford-02": {"ate": {"trans_rmse_m": 263.27, "align": "none"},
                                              "frames": 8618}},
                        "lengths_m": [100, 200],
                        "provenance": {"git_commit": "abc"}})");
}

}  // namespace

TEST(ReportCheck, IdenticalReportPasses) {
  const CheckResult r = compare_reports(baseline(), baseline(), CheckOptions{});
  EXPECT_TRUE(r.differences.empty());
  EXPECT_EQ(r.keys_compared, 5u);  // provenance is ignored
}

TEST(ReportCheck, AChangedValueIsNamed) {
  json report = baseline();
  report["rows"]["Oxford-02"]["ate"]["trans_rmse_m"] = 263.30;
  const CheckResult r = compare_reports(baseline(), report, CheckOptions{});
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences[0].key, "rows.Oxford-02.ate.trans_rmse_m");
}

TEST(ReportCheck, TolerancesAndOverrides) {
  json report = baseline();
  report["rows"]["Oxford-02"]["ate"]["trans_rmse_m"] = 263.30;
  CheckOptions loose;
  loose.tolerance = {1e-3, 0};  // 0.26 allowed
  EXPECT_TRUE(compare_reports(baseline(), report, loose).differences.empty());
  CheckOptions override_tight = loose;
  override_tight.overrides.push_back(parse_tolerance_override("rows.*.trans_rmse_m=0,0.01"));
  EXPECT_EQ(compare_reports(baseline(), report, override_tight).differences.size(), 1u);
}

TEST(ReportCheck, MissingKeysStringsAndArrays) {
  json report = baseline();
  report["rows"]["Oxford-02"].erase("frames");
  report["rows"]["Oxford-02"]["ate"]["align"] = "sim3";
  report["lengths_m"] = json::array({100});
  report["extra"] = 1;
  report["provenance"]["git_commit"] = "def";
  const CheckResult r = compare_reports(baseline(), report, CheckOptions{});
  EXPECT_EQ(r.differences.size(), 3u);
  ASSERT_EQ(r.new_keys.size(), 1u);
  EXPECT_EQ(r.new_keys[0], "extra");
}

TEST(ReportCheck, NanInTheReportFails) {
  json report = baseline();
  report["rows"]["Oxford-02"]["ate"]["trans_rmse_m"] = nullptr;  // how JSON carries a NaN
  EXPECT_EQ(compare_reports(baseline(), report, CheckOptions{}).differences.size(), 1u);
}

TEST(ReportCheck, OverrideSyntaxErrors) {
  EXPECT_THROW(parse_tolerance_override("nokey"), std::invalid_argument);
  EXPECT_THROW(parse_tolerance_override("a=x"), std::invalid_argument);
  EXPECT_THROW(parse_tolerance_override("a=-1"), std::invalid_argument);
  const auto [pattern, t] = parse_tolerance_override("rows.*=0.01,0.5");
  EXPECT_EQ(pattern, "rows.*");
  EXPECT_DOUBLE_EQ(t.rel, 0.01);
  EXPECT_DOUBLE_EQ(t.abs, 0.5);
}
