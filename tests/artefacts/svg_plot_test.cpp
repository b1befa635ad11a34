// The CLI's plot kit (client/svg_plot.h), shared by the report's plots and the disturbance
// pictures: round ticks, units in the labels, every point drawn at its value, a caption, and
// well-formed XML. Exact where the kit only copies numbers.
#include "svg_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "xml_check.h"

namespace {

namespace svg = furrow::client::svg;

// A tick is "round" when it is k x {1, 2, 5} x 10^n for an integer k.
bool round_step(double step) {
  const double mag = std::pow(10, std::floor(std::log10(step)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (std::abs(step - m * mag) < 1e-9 * step) return true;
  return false;
}

TEST(SvgPlot, TicksAreRoundAndCoverTheRange) {
  // The report's old ticks were (hi - lo) / 4 apart: 69.2786, 88.3288 for this range.
  for (auto [lo, hi] : {std::pair{50.2284, 126.3301}, {-7.52903e-05, 3.1e-4}, {0.0, 1.0},
                        {-120.0, 45.0}}) {
    const auto t = svg::ticks(lo, hi);
    ASSERT_GE(t.size(), 3u) << lo << " .. " << hi;
    ASSERT_LE(t.size(), 11u);
    const double step = t[1] - t[0];
    EXPECT_TRUE(round_step(step)) << step;
    EXPECT_GE(t.front(), lo - 1e-12);
    EXPECT_LE(t.back(), hi + 1e-12);
    EXPECT_LT(t.front() - lo, step + 1e-12);  // no gap of a whole step at either end
    EXPECT_LT(hi - t.back(), step + 1e-12);
    for (double v : t) EXPECT_NEAR(std::remainder(v, step), 0.0, 1e-9 * step);
  }
}

TEST(SvgPlot, LabelsCarryTheUnitOfTheFieldName) {
  EXPECT_EQ(svg::label_with_unit("gang_angle_deg"), "gang angle (deg)");
  EXPECT_EQ(svg::label_with_unit("draft_n"), "draft (N)");
  EXPECT_EQ(svg::label_with_unit("speed_m_s"), "speed (m/s)");
  EXPECT_EQ(svg::label_with_unit("depth_m"), "depth (m)");
  EXPECT_EQ(svg::label_with_unit("time_s"), "time (s)");
  EXPECT_EQ(svg::label_with_unit("peak_torque_nm"), "peak torque (N m)");
  EXPECT_EQ(svg::label_with_unit("label"), "label");
}

TEST(SvgPlot, LinePlotDrawsEveryPointAtItsValueWithRoundTicksAndItsCaption) {
  svg::Series a{"disc", {0, 10, 30}, {9.4, 19.1, 74.67}, {0.5, 0.4, 0.7}};
  svg::Series b{"hoe", {0, 10, 30}, {12.5, 20.0, 60.25}, {}};
  const std::string caption = "fidelity test; seed 1; model furrow-0.4.0";
  const std::string text =
      svg::line_plot("draft (N) against gang angle (deg)", "gang angle (deg)", "draft (N)",
                     {a, b}, false, caption);
  const auto doc = furrow::test::parse_xml(text);
  ASSERT_TRUE(doc.ok) << doc.error;
  std::vector<std::pair<double, double>> points;
  for (const auto* e : doc.named("circle"))
    points.push_back({std::stod(e->attributes.at("data-x")), std::stod(e->attributes.at("data-y"))});
  ASSERT_EQ(points.size(), 6u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(points[i], (std::pair{a.x[i], a.y[i]}));
    EXPECT_EQ(points[3 + i], (std::pair{b.x[i], b.y[i]}));
  }
  std::vector<double> xs, ys;
  bool captioned = false;
  for (const auto* e : doc.named("text")) {
    auto cls = e->attributes.find("class");
    if (cls == e->attributes.end()) continue;
    if (cls->second == "tick-x") xs.push_back(std::stod(e->text));
    if (cls->second == "tick-y") ys.push_back(std::stod(e->text));
    if (cls->second == "caption") captioned = e->text == caption;
  }
  EXPECT_TRUE(captioned);
  for (const auto* ticks : {&xs, &ys}) {
    ASSERT_GE(ticks->size(), 3u);
    EXPECT_TRUE(round_step((*ticks)[1] - (*ticks)[0])) << (*ticks)[1] - (*ticks)[0];
  }
  EXPECT_EQ(xs.front(), 0);
  EXPECT_EQ(xs.back(), 30);
}

TEST(SvgPlot, BarChartHasABarPerValue) {
  const std::string text = svg::bar_chart("Mean draft by opener", "draft (N)",
                                          {{"a", {12.5, 0.3}}, {"b", {-4.0, 0.0}}}, "fidelity mini");
  const auto doc = furrow::test::parse_xml(text);
  ASSERT_TRUE(doc.ok) << doc.error;
  std::vector<double> values;
  for (const auto* e : doc.named("rect"))
    if (e->attributes.count("data-value")) values.push_back(std::stod(e->attributes.at("data-value")));
  EXPECT_EQ(values, (std::vector<double>{12.5, -4.0}));
}

}  // namespace
