// Unit tests of the loop's exact statistics against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "furrow/loop/statistics.h"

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

}  // namespace
}  // namespace furrow::loop
