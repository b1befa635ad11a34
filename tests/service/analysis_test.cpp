// The study analysis: polynomial fits recover exact polynomials (to round-off), trends are fitted
// per swept axis, comparisons are ranked by draft.
#include "analysis.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace {

namespace v1 = furrow::v1;

TEST(Analysis, FitsRecoverExactPolynomials) {
  const std::vector<double> x = {0, 10, 20, 30, 40};
  std::vector<double> lin, quad;
  for (double v : x) {
    lin.push_back(90 + 1.8 * v);
    quad.push_back(90 + 1.8 * v - 0.02 * v * v);
  }
  const auto l = furrow::server::fit_polynomial(x, lin, 1);
  ASSERT_EQ(l.coefficients.size(), 2u);
  // Exact data: only floating-point round-off separates the fit from the truth (1e-9 relative
  // is many orders above double precision for 5 points of magnitude 1e2).
  EXPECT_NEAR(l.coefficients[0], 90, 1e-9 * 90);
  EXPECT_NEAR(l.coefficients[1], 1.8, 1e-9 * 90);
  EXPECT_NEAR(l.r2, 1, 1e-12);
  const auto q = furrow::server::fit_polynomial(x, quad, 2);
  ASSERT_EQ(q.coefficients.size(), 3u);
  EXPECT_NEAR(q.coefficients[2], -0.02, 1e-9);
  EXPECT_NEAR(q.coefficients[1], 1.8, 1e-8);
  // Underdetermined: a quadratic needs at least 4 points (one residual degree of freedom).
  EXPECT_TRUE(furrow::server::fit_polynomial({0, 1, 2}, {0, 1, 4}, 2).coefficients.empty());
}

v1::Run run(const std::string& tool, double gang, double draft) {
  v1::Run r;
  r.set_run_id(tool + std::to_string(gang));
  r.set_state(v1::RUN_STATE_SUCCEEDED);
  if (tool == "disc") {
    r.mutable_spec()->mutable_tool()->mutable_disc();
  } else {
    r.mutable_spec()->mutable_tool()->mutable_hoe()->set_preset(tool);
  }
  r.mutable_spec()->mutable_point()->set_gang_angle_deg(gang);
  r.mutable_summary()->mutable_draft_n()->set_mean(draft);
  r.mutable_summary()->set_model_version("m1");
  return r;
}

TEST(Analysis, SweepTrendsAndComparisonRankings) {
  v1::StudySpec sweep;
  sweep.set_kind(v1::STUDY_KIND_SWEEP);
  for (double g : {0.0, 10.0, 20.0}) sweep.mutable_grid()->add_gang_angle_deg(g);
  const auto a = nlohmann::json::parse(furrow::server::analyse(
      sweep, {run("disc", 0, 100), run("disc", 10, 120), run("disc", 20, 140)}, nullptr));
  ASSERT_EQ(a["trends"].size(), 1u);  // only draft was measured
  EXPECT_EQ(a["trends"][0]["output"], "draft_n");
  EXPECT_NEAR(a["trends"][0]["linear"]["coefficients"][1].get<double>(), 2.0, 1e-9);

  v1::StudySpec cmp;
  cmp.set_kind(v1::STUDY_KIND_COMPARISON);
  const auto b = nlohmann::json::parse(furrow::server::analyse(
      cmp, {run("triple_shoot", 0, 300), run("single_shoot_spread", 0, 200)}, nullptr));
  ASSERT_EQ(b["rankings"].size(), 1u);
  EXPECT_EQ(b["rankings"][0]["ranking"][0]["tool"], "hoe:single_shoot_spread");
  EXPECT_EQ(b["rankings"][0]["ranking"][1]["rank"], 2);
}

// The vane calibration inverts each line at the target torque: exact lines (to round-off) give
// the exact modulus. The study's reading (metric study_reading_peak_nm) gets a line of its own
// when every run stores it.
TEST(Analysis, CalibrationInvertsTheTorqueLineAndTheStudysReading) {
  v1::StudySpec cal;
  cal.set_kind(v1::STUDY_KIND_CALIBRATION);
  cal.mutable_calibration()->set_target_torque_nm(2.14);
  std::vector<v1::Run> runs;
  for (double e : {2e5, 1e6, 1e7, 1e8}) {
    v1::Run r;
    r.set_state(v1::RUN_STATE_SUCCEEDED);
    r.mutable_spec()->mutable_soil()->set_effective_modulus_pa(e);
    r.mutable_summary()->set_peak_torque_nm(0.1 + 1e-8 * e);  // 2.14 N m at 2.04e8 Pa: outside
    auto* m = r.mutable_summary()->add_metrics();
    m->set_name("study_reading_peak_nm");
    m->set_value(0.025 + 1.2e-7 * e);  // 2.14 N m at 1.7625e7 Pa: inside
    runs.push_back(r);
  }
  const auto a = nlohmann::json::parse(furrow::server::analyse(cal, runs, nullptr));
  const auto& c = a["calibration"];
  EXPECT_NEAR(c["modulus_at_target_pa"].get<double>(), 2.04e8, 1e-6 * 2.04e8);
  EXPECT_TRUE(c["extrapolated"].get<bool>());
  ASSERT_TRUE(c.contains("study_reading"));
  EXPECT_NEAR(c["study_reading"]["modulus_at_target_pa"].get<double>(), 1.7625e7, 1e-6 * 1.7625e7);
  EXPECT_FALSE(c["study_reading"]["extrapolated"].get<bool>());
  runs.back().mutable_summary()->clear_metrics();  // one run without the reading: no second line
  const auto b = nlohmann::json::parse(furrow::server::analyse(cal, runs, nullptr));
  EXPECT_FALSE(b["calibration"].contains("study_reading"));
}

}  // namespace
