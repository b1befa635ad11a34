// Unit tests of the loop's exact statistics against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "furrow/loop/statistics.h"
#include "internal.h"

namespace furrow::loop {
namespace {

TEST(ChiSquare, TwoDofIsExponential) {
  // chi-square with 2 dof: P(X >= x) = exp(-x/2) exactly; the series/continued fraction are
  // accurate to ~1e-15 relative, so 1e-12 is generous.
  for (double x : {0.1, 1.0, 2.0, 5.0, 13.8, 40.0})
    EXPECT_NEAR(chi_square_sf(x, 2), std::exp(-x / 2), 1e-12 * std::exp(-x / 2) + 1e-300) << x;
}

TEST(ChiSquare, OneDofIsErfc) {
  for (double x : {0.01, 0.5, 1.0, 3.84, 6.63, 25.0})
    EXPECT_NEAR(chi_square_sf(x, 1), std::erfc(std::sqrt(x / 2)), 1e-12) << x;
}

TEST(ChiSquare, TabulatedQuantiles) {
  // Tabulated 5 % and 1 % points (given to 3 decimals, so 1e-4 in probability).
  EXPECT_NEAR(chi_square_sf(18.307, 10), 0.05, 1e-4);
  EXPECT_NEAR(chi_square_sf(23.209, 10), 0.01, 1e-4);
  EXPECT_NEAR(chi_square_sf(124.342, 100), 0.05, 1e-4);
  EXPECT_DOUBLE_EQ(chi_square_sf(0, 3), 1.0);
  EXPECT_THROW(chi_square_sf(1, 0), std::invalid_argument);
}

TEST(ChiSquare, InverseTailMatchesTablesAndTheNormal) {
  // Tabulated points (3 decimals), and for 1 dof the square of the normal quantile:
  // P(chi2_1 >= z^2) = P(|Z| >= z), z(0.995) = 2.5758293.
  EXPECT_NEAR(chi_square_isf(0.05, 10), 18.307, 1e-3);
  EXPECT_NEAR(chi_square_isf(0.01, 10), 23.209, 1e-3);
  EXPECT_NEAR(chi_square_isf(0.01, 1), 2.5758293 * 2.5758293, 1e-6);
  for (double p : {0.3, 0.01, 1e-6}) EXPECT_NEAR(chi_square_sf(chi_square_isf(p, 3), 3), p, 1e-9 * p);
  EXPECT_THROW(chi_square_isf(0, 1), std::invalid_argument);
}

TEST(StudentT, ClosedFormsForOneAndTwoDof) {
  // 1 dof is the Cauchy law, 2 dof has P(T >= t) = 1/2 - t / (2 sqrt(2 + t^2)).
  for (double t : {-3.0, -0.5, 0.0, 0.2, 1.0, 4.0, 50.0}) {
    EXPECT_NEAR(student_t_sf(t, 1), 0.5 - std::atan(t) / std::numbers::pi, 1e-12) << t;
    EXPECT_NEAR(student_t_sf(t, 2), 0.5 - t / (2 * std::sqrt(2 + t * t)), 1e-12) << t;
  }
  EXPECT_NEAR(student_t_sf(1.959964, std::numeric_limits<double>::infinity()), 0.025, 1e-7);
  EXPECT_NEAR(student_t_sf(2.5, 1e6), 0.5 * std::erfc(2.5 / std::sqrt(2.0)), 1e-7);
  EXPECT_THROW(student_t_sf(1, 0), std::invalid_argument);
}

TEST(StudentT, TabulatedTwoSidedFivePercentPoints) {
  // t(0.975) to 3 decimals; a large dof approaches the normal's 1.95996.
  const std::pair<double, double> table[] = {{1, 12.706}, {3, 3.182}, {10, 2.228}, {30, 2.042}};
  for (const auto& [dof, t] : table) EXPECT_NEAR(student_t_isf(0.025, dof), t, 1e-3) << dof;
  EXPECT_NEAR(student_t_isf(0.025, 1e7), 1.959964, 1e-5);
  // Huge dof (a Welch-Satterthwaite dof where one variance is tiny) is the normal, not noise.
  for (double dof : {1e9, 1e16, 1e300}) EXPECT_NEAR(student_t_isf(0.025, dof), 1.959964, 1e-6);
  // A fractional dof (Welch-Satterthwaite's) lies between its neighbours: 4 dof 2.776.
  EXPECT_LT(student_t_isf(0.025, 3.5), 3.182);
  EXPECT_GT(student_t_isf(0.025, 3.5), 2.776);
  EXPECT_THROW(student_t_isf(0.5, 3), std::invalid_argument);
}

TEST(FitOneParameter, RecoversExactSlopeAndCurvatureSigma) {
  std::vector<double> a{1, 2, 3, 4}, b;
  for (double x : a) b.push_back(0.7 * x);
  const auto f = fit_one_parameter(a, b, -10, 10);
  EXPECT_NEAR(f.delta, 0.7, 1e-14);
  EXPECT_NEAR(f.sigma, 1 / std::sqrt(30.0), 1e-14);  // 1 / sqrt(sum a^2)
  EXPECT_NEAR(f.chi2, 0, 1e-24);
  EXPECT_FALSE(f.at_bound);
}

TEST(FitOneParameter, ClampsToRangeAndReportsChi2There) {
  std::vector<double> a{1, 1}, b{2, 2};
  const auto f = fit_one_parameter(a, b, -1, 0.5);
  EXPECT_TRUE(f.at_bound);
  EXPECT_DOUBLE_EQ(f.delta, 0.5);
  EXPECT_DOUBLE_EQ(f.chi2, 2 * 1.5 * 1.5);
}

TEST(FitOneParameter, DegenerateWhenNothingMoves) {
  std::vector<double> a{0, 0}, b{1, 2};
  const auto f = fit_one_parameter(a, b, -1, 1);
  EXPECT_TRUE(f.degenerate);
  EXPECT_DOUBLE_EQ(f.delta, 0);
  EXPECT_DOUBLE_EQ(f.chi2, 5);
}

TEST(FitLine, ExactLineAndUnitVarianceError) {
  std::vector<double> x{0, 1, 2, 3}, y{1, 3, 5, 7};
  const auto f = fit_line(x, y);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.slope, 2, 1e-14);
  EXPECT_NEAR(f.intercept, 1, 1e-14);
  EXPECT_NEAR(f.slope_se_unit, 1 / std::sqrt(5.0), 1e-14);  // Sxx = 5
  EXPECT_FALSE(fit_line(std::vector<double>{1, 1, 1}, std::vector<double>{1, 2, 3}).ok);
}

// The model noise of a lateral force sampled at gang 0 (near zero: a few N either way), 15 and
// 30 deg (50 and 100 N, one run's scatter 2 - 3 N), four seeds. The near-zero row must not set
// the other rows' sigma (issue 20: a relative pool made the gang-30 sigma tens of N and hid the
// lateral force, a free-rolling disc's fingerprint), and its own sigma must stay its scatter.
TEST(ModelNoise, ARowNearZeroDoesNotSetTheOthersSigma) {
  detail::ObservationSet obs;
  for (std::size_t row = 0; row < 3; ++row) obs.keys.push_back({row, Output::kLateral});
  const std::vector<std::vector<double>> per_seed = {
      {-3.0, 50.0, 100.0}, {2.0, 52.0, 104.0}, {-1.0, 48.0, 97.0}, {4.0, 51.0, 101.0}};
  const detail::NoiseEstimate e = detail::estimate_noise(obs, per_seed);
  // each row's own sample sd
  std::vector<double> own(3, 0);
  for (std::size_t i = 0; i < 3; ++i) {
    double m = 0, v = 0;
    for (const auto& s : per_seed) m += s[i] / 4;
    for (const auto& s : per_seed) v += (s[i] - m) * (s[i] - m) / 3;
    own[i] = std::sqrt(v);
  }
  // The two resolved rows pool their var / mean^2 (2.92 / 50.25^2 and 8.33 / 100.5^2), an sd of
  // 3.1 % (3.1 N at 100 N): each row's sigma lies between its own scatter and that pool's, so
  // within a factor 1.5 of its own here; pooling the gang-0 row's too (9.7 / 0.25) gave 156 and
  // 312 N at gang 15 and 30.
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_LT(e.sd_single[i], 1.5 * own[i]) << "row " << i;
    EXPECT_GT(e.sd_single[i], own[i] / 1.5) << "row " << i;
  }
  // The near-zero row keeps its absolute scatter (the only such row: its own variance).
  EXPECT_NEAR(e.sd_single[0], own[0], 1e-12);
  ASSERT_EQ(e.per_output.size(), 1u);
  EXPECT_LT(e.per_output[0].relative_sd, 0.05);
}

}  // namespace
}  // namespace furrow::loop
