#pragma once
// The CLI's one SVG plot kit: the report's plots (report_html.cpp) and the disturbance pictures
// (pictures.cpp) draw their axes with it, so both have round ticks (1, 2, 5 x 10^k), units in the
// axis labels and a provenance caption. Plain strings, no dependencies: tests parse the output
// as XML.
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace furrow::client::svg {

// printf-formatted number (the pictures' coordinates use "%.2f").
std::string number(double v, const char* fmt = "%.4g");

// Round tick positions (1, 2, 5 x 10^k) covering [lo, hi], about five of them.
std::vector<double> ticks(double lo, double hi);

// A plot frame: data box [x0, x1] x [y0, y1] mapped onto the pixel box.
struct Frame {
  double x0, x1, y0, y1;
  double left = 70, top = 40, width = 600, height = 300;
  double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

// The frame's box, its ticks (labels = tick x scale, e.g. 1000 for m shown in mm) and the two
// axis labels.
void axes(std::ostringstream& s, const Frame& f, const std::string& xlabel,
          const std::string& ylabel, double xscale = 1, double yscale = 1);

// The <svg> element with a <title> (the caption tools show on hover).
std::string open_svg(double w, double h, const std::string& title);

// A contract field name as an axis label with its unit: "gang_angle_deg" -> "gang angle (deg)",
// "draft_n" -> "draft (N)", "speed_m_s" -> "speed (m/s)", "time_s" -> "time (s)".
std::string label_with_unit(const std::string& field);

// One line (or set of points with +- err bars) of a line plot.
struct Series {
  std::string name;
  std::vector<double> x, y, err;
};

// Lines (lines_only) or points joined by lines with their error bars, a legend on the right and
// the caption (fidelity, seed and model version of what is drawn) under the plot.
std::string line_plot(const std::string& title, const std::string& xlabel,
                      const std::string& ylabel, const std::vector<Series>& series,
                      bool lines_only, const std::string& caption);

// One bar per (name, (value, standard error)), the value's size drawn with its +- bar.
std::string bar_chart(const std::string& title, const std::string& ylabel,
                      const std::vector<std::pair<std::string, std::pair<double, double>>>& bars,
                      const std::string& caption);

}  // namespace furrow::client::svg
