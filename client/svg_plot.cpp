// The CLI's SVG plot kit (svg_plot.h).
#include "svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "html_escape.h"

namespace furrow::client::svg {
namespace {

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                          "#9467bd", "#8c564b", "#e377c2", "#17becf"};

}  // namespace

std::string number(double v, const char* fmt) {
  char b[32];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

std::vector<double> ticks(double lo, double hi) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / 5, mag = std::pow(10, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * mag) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step)
    t.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
  return t;
}

void axes(std::ostringstream& s, const Frame& f, const std::string& xlabel,
          const std::string& ylabel, double xscale, double yscale) {
  s << "<rect x='" << f.left << "' y='" << f.top << "' width='" << f.width << "' height='"
    << f.height << "' fill='none' stroke='#333'/>\n";
  for (double t : ticks(f.x0, f.x1)) {
    s << "<line x1='" << f.px(t) << "' y1='" << f.top + f.height << "' x2='" << f.px(t) << "' y2='"
      << f.top + f.height + 5 << "' stroke='#333'/><text class='tick-x' x='" << f.px(t) << "' y='"
      << f.top + f.height + 18 << "' font-size='11' text-anchor='middle'>" << number(t * xscale)
      << "</text>\n";
  }
  for (double t : ticks(f.y0, f.y1)) {
    s << "<line x1='" << f.left - 5 << "' y1='" << f.py(t) << "' x2='" << f.left << "' y2='"
      << f.py(t) << "' stroke='#333'/><text class='tick-y' x='" << f.left - 8 << "' y='"
      << f.py(t) + 4 << "' font-size='11' text-anchor='end'>" << number(t * yscale) << "</text>\n";
  }
  s << "<text x='" << f.left + f.width / 2 << "' y='" << f.top + f.height + 36
    << "' font-size='12' text-anchor='middle'>" << esc(xlabel) << "</text>\n";
  s << "<text x='16' y='" << f.top + f.height / 2 << "' font-size='12' text-anchor='middle' "
    << "transform='rotate(-90 16 " << f.top + f.height / 2 << ")'>" << esc(ylabel) << "</text>\n";
}

std::string open_svg(double w, double h, const std::string& title) {
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h
    << "' viewBox='0 0 " << w << " " << h << "' font-family='sans-serif'>\n<title>" << esc(title)
    << "</title>\n";
  return s.str();
}

std::string label_with_unit(const std::string& field) {
  // Longest suffix first: "_m_s" before "_s" and "_m".
  static const std::pair<const char*, const char*> kUnits[] = {
      {"_m_s", "m/s"}, {"_deg", "deg"}, {"_nm", "N m"}, {"_n", "N"},
      {"_m", "m"},     {"_s", "s"},     {"_pa", "Pa"}};
  std::string name = field, unit;
  for (const auto& [suffix, u] : kUnits) {
    const std::string sfx = suffix;
    if (name.size() > sfx.size() && name.compare(name.size() - sfx.size(), sfx.size(), sfx) == 0) {
      name.resize(name.size() - sfx.size());
      unit = u;
      break;
    }
  }
  std::replace(name.begin(), name.end(), '_', ' ');
  return unit.empty() ? name : name + " (" + unit + ")";
}

std::string line_plot(const std::string& title, const std::string& xlabel,
                      const std::string& ylabel, const std::vector<Series>& series,
                      bool lines_only, const std::string& caption) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double e = i < s.err.size() ? s.err[i] : 0;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i] - e);
      y1 = std::max(y1, s.y[i] + e);
    }
  }
  if (!std::isfinite(x0)) return "<p>no data for " + esc(title) + "</p>";
  if (x1 == x0) {
    x0 -= 1;
    x1 += 1;
  }
  if (y1 == y0) {
    y0 -= 1;
    y1 += 1;
  }
  const double pad = 0.05 * (y1 - y0);
  Frame f{x0, x1, y0 - pad, y1 + pad};
  f.width = 480;
  f.height = 260;
  const double legend_x = f.left + f.width + 12;
  std::ostringstream o;
  o << open_svg(legend_x + 150, f.top + f.height + 64, title + "; " + caption);
  o << "<text x='" << f.left << "' y='22' font-size='13'>" << esc(title) << "</text>\n";
  for (double t : ticks(f.y0, f.y1))
    o << "<line x1='" << f.left << "' x2='" << f.left + f.width << "' y1='" << f.py(t) << "' y2='"
      << f.py(t) << "' stroke='#eee'/>\n";
  axes(o, f, xlabel, ylabel);
  for (size_t si = 0; si < series.size(); ++si) {
    const auto& s = series[si];
    const char* col = kColours[si % 8];
    o << "<polyline class='series' fill='none' stroke='" << col << "' stroke-width='1.5' points='";
    for (size_t i = 0; i < s.x.size(); ++i)
      o << number(f.px(s.x[i]), "%.2f") << "," << number(f.py(s.y[i]), "%.2f") << " ";
    o << "'/>\n";
    if (!lines_only) {
      for (size_t i = 0; i < s.x.size(); ++i) {
        o << "<circle class='point' data-x='" << number(s.x[i], "%.9g") << "' data-y='"
          << number(s.y[i], "%.9g") << "' cx='" << number(f.px(s.x[i]), "%.2f") << "' cy='"
          << number(f.py(s.y[i]), "%.2f") << "' r='3' fill='" << col << "'/>\n";
        if (i < s.err.size() && s.err[i] > 0) {
          o << "<line x1='" << f.px(s.x[i]) << "' x2='" << f.px(s.x[i]) << "' y1='"
            << f.py(s.y[i] - s.err[i]) << "' y2='" << f.py(s.y[i] + s.err[i]) << "' stroke='"
            << col << "'/>\n";
        }
      }
    }
    o << "<text x='" << legend_x << "' y='" << f.top + 14 * (si + 1) << "' font-size='11' fill='"
      << col << "'>" << esc(s.name) << "</text>\n";
  }
  o << "<text class='caption' x='" << f.left << "' y='" << f.top + f.height + 56
    << "' font-size='11'>" << esc(caption) << "</text>\n</svg>\n";
  return o.str();
}

std::string bar_chart(const std::string& title, const std::string& ylabel,
                      const std::vector<std::pair<std::string, std::pair<double, double>>>& bars,
                      const std::string& caption) {
  double ymax = 0;
  for (const auto& [n, v] : bars) ymax = std::max(ymax, std::abs(v.first) + v.second);
  if (ymax == 0) ymax = 1;
  Frame f{0, 1, 0, ymax * 1.1};
  f.width = 560;
  f.height = 240;
  std::ostringstream o;
  o << open_svg(f.left + f.width + 20, f.top + f.height + 84, title + "; " + caption);
  o << "<text x='" << f.left << "' y='22' font-size='13'>" << esc(title) << "</text>\n";
  // The x axis carries the bars' names, not numbers: the y axis alone.
  o << "<rect x='" << f.left << "' y='" << f.top << "' width='" << f.width << "' height='"
    << f.height << "' fill='none' stroke='#333'/>\n";
  for (double t : ticks(f.y0, f.y1))
    o << "<line x1='" << f.left - 5 << "' y1='" << f.py(t) << "' x2='" << f.left << "' y2='"
      << f.py(t) << "' stroke='#333'/><text class='tick-y' x='" << f.left - 8 << "' y='"
      << f.py(t) + 4 << "' font-size='11' text-anchor='end'>" << number(t) << "</text>\n";
  o << "<text x='16' y='" << f.top + f.height / 2 << "' font-size='12' text-anchor='middle' "
    << "transform='rotate(-90 16 " << f.top + f.height / 2 << ")'>" << esc(ylabel) << "</text>\n";
  const double bw = f.width / std::max<size_t>(1, bars.size());
  for (size_t i = 0; i < bars.size(); ++i) {
    const auto& [value, se] = bars[i].second;
    const double v = std::abs(value);
    const double x = f.left + i * bw + bw * 0.15, mid = x + bw * 0.35;
    o << "<rect class='bar' data-value='" << number(value, "%.9g") << "' x='" << x << "' y='"
      << f.py(v) << "' width='" << bw * 0.7 << "' height='" << f.py(0) - f.py(v) << "' fill='"
      << kColours[i % 8] << "'/>\n";
    if (se > 0)
      o << "<line x1='" << mid << "' x2='" << mid << "' y1='" << f.py(v - se) << "' y2='"
        << f.py(v + se) << "' stroke='#333'/>\n";
    o << "<text x='" << mid << "' y='" << f.top + f.height + 14
      << "' font-size='11' text-anchor='middle'>" << esc(bars[i].first) << "</text>\n";
    o << "<text x='" << mid << "' y='" << f.py(v + se) - 4
      << "' font-size='11' text-anchor='middle'>" << number(value) << "</text>\n";
  }
  o << "<text class='caption' x='" << f.left << "' y='" << f.top + f.height + 56
    << "' font-size='11'>" << esc(caption) << "</text>\n</svg>\n";
  return o.str();
}

}  // namespace furrow::client::svg
