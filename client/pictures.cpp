// SVG for the disturbance pictures. Plain strings, no dependencies beyond the proto: the report
// embeds them inline, export writes them as files, and tests parse them as XML. Axes, ticks and
// frames: svg_plot.h, shared with the report's plots.
#include "pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "html_escape.h"
#include "svg_plot.h"

namespace furrow::client {
namespace v1 = furrow::v1;
namespace {

using svg::axes;
using svg::Frame;
using svg::open_svg;

}  // namespace

std::string provenance(const v1::Run& run) {
  const auto& m = run.summary();
  return "run " + run.run_id() + " (" + run.spec().label() + "): fidelity " + m.fidelity() +
         ", seed " + std::to_string(m.seed()) + ", model " + m.model_version();
}

bool has_top_view(const v1::Run& run) {
  const auto& t = run.summary().top_view();
  return t.nx() > 0 && t.ny() > 0;
}
bool has_cross_section(const v1::Run& run) {
  const auto& m = run.summary();
  return m.furrow_profile_x_m_size() > 0 &&
         m.furrow_profile_before_z_m_size() == m.furrow_profile_x_m_size() &&
         m.furrow_profile_after_z_m_size() == m.furrow_profile_x_m_size();
}

std::string top_view_svg(const v1::Run& run) {
  const auto& m = run.summary();
  const v1::TopView& t = m.top_view();
  const long n = static_cast<long>(t.nx()) * t.ny();
  if (t.nx() <= 0 || t.ny() <= 0 || !(t.cell_m() > 0) ||
      static_cast<long>(t.top_disturbed().size()) != n)
    throw std::invalid_argument("top_view: raster of run " + run.run_id() + " is inconsistent");
  // Travel (y) runs left to right, lateral x bottom to top; equal scales so the bin is true to
  // shape.
  Frame f{t.y0_m(), t.y0_m() + t.ny() * t.cell_m(), t.x0_m(), t.x0_m() + t.nx() * t.cell_m()};
  f.width = 640;
  f.height = std::clamp(f.width * (f.y1 - f.y0) / (f.x1 - f.x0), 120.0, 640.0);
  const double cw = f.width / t.ny(), ch = f.height / t.nx();
  std::ostringstream s;
  s << open_svg(f.left + f.width + 30, f.top + f.height + 90,
                "Top view of disturbed soil, " + provenance(run));
  s << "<rect x='" << f.left << "' y='" << f.top << "' width='" << f.width << "' height='"
    << f.height << "' fill='#f4f1ea'/>\n<g fill='#e8772e' stroke='none'>\n";
  const std::string& d = t.top_disturbed();
  int cells = 0;
  for (int ix = 0; ix < t.nx(); ++ix) {
    int iy = 0;
    while (iy < t.ny()) {
      if (d[static_cast<std::size_t>(iy) * t.nx() + ix] != 1) {
        ++iy;
        continue;
      }
      int end = iy;
      while (end < t.ny() && d[static_cast<std::size_t>(end) * t.nx() + ix] == 1) ++end;
      // Row ix spans x0 + [ix, ix+1) cell: its top edge in pixels is py(x0 + (ix+1) cell).
      s << "<rect class='disturbed' data-cells='" << end - iy << "' x='"
        << svg::number(f.px(t.y0_m() + iy * t.cell_m()), "%.2f") << "' y='"
        << svg::number(f.py(t.x0_m() + (ix + 1) * t.cell_m()), "%.2f") << "' width='"
        << svg::number(cw * (end - iy), "%.2f") << "' height='" << svg::number(ch, "%.2f") << "'/>\n";
      cells += end - iy;
      iy = end;
    }
  }
  s << "</g>\n";
  // Tool path: the furrow centre line from the start to the end of travel, arrow = direction.
  const double ys = std::max(m.travel_start_y_m(), f.x0), ye = std::min(m.travel_end_y_m(), f.x1);
  if (ye > ys) {
    const double yp = f.py(m.tool_path_x_m());
    s << "<defs><marker id='arrow' markerWidth='10' markerHeight='8' refX='9' refY='4' "
         "orient='auto'><path d='M0,0 L10,4 L0,8 z' fill='#1f4e9c'/></marker></defs>\n"
      << "<line class='tool-path' x1='" << f.px(ys) << "' y1='" << yp << "' x2='" << f.px(ye)
      << "' y2='" << yp
      << "' stroke='#1f4e9c' stroke-width='1.5' stroke-dasharray='6 4' "
         "marker-end='url(#arrow)'/>\n<text x='"
      << f.px(ye) - 4 << "' y='" << yp - 6
      << "' font-size='11' fill='#1f4e9c' text-anchor='end'>tool path, travel +y</text>\n";
  }
  axes(s, f, "y, along travel (m)", "x, lateral (m)", 1, 1);
  s << "<text x='" << f.left << "' y='24' font-size='13'>Top view: soil displaced more than "
    << svg::number(m.disturbed_threshold_m() * 1000) << " mm (orange), " << cells << " of " << n
    << " cells of " << svg::number(t.cell_m() * 1000) << " mm</text>\n";
  s << "<text x='" << f.left << "' y='" << f.top + f.height + 56 << "' font-size='11'>"
    << esc(provenance(run)) << "</text>\n</svg>\n";
  return s.str();
}

std::string cross_section_svg(const v1::Run& run) {
  const auto& m = run.summary();
  if (!has_cross_section(run))
    throw std::invalid_argument("cross_section: run " + run.run_id() + " has no profiles");
  const int n = m.furrow_profile_x_m_size();
  double zlo = INFINITY, zhi = -INFINITY;
  for (int i = 0; i < n; ++i)
    for (double z : {m.furrow_profile_before_z_m(i), m.furrow_profile_after_z_m(i)})
      if (std::isfinite(z)) {
        zlo = std::min(zlo, z);
        zhi = std::max(zhi, z);
      }
  const double depth = run.spec().point().depth_m();
  if (depth > 0 && m.surface_z_m() > 0) zlo = std::min(zlo, m.surface_z_m() - depth);
  if (!std::isfinite(zlo)) zlo = zhi = 0;
  const double pad = std::max(0.005, 0.1 * (zhi - zlo));
  Frame f{m.furrow_profile_x_m(0), m.furrow_profile_x_m(n - 1), zlo - pad, zhi + pad};
  if (!(f.x1 > f.x0)) f.x1 = f.x0 + 1e-3;
  std::ostringstream s;
  s << open_svg(f.left + f.width + 30, f.top + f.height + 90,
                "Furrow cross-section, " + provenance(run));
  auto line = [&](const char* cls, const google::protobuf::RepeatedField<double>& z,
                  const char* style) {
    s << "<polyline class='" << cls << "' fill='none' " << style << " points='";
    for (int i = 0; i < n; ++i)
      if (std::isfinite(z[i]))
        s << svg::number(f.px(m.furrow_profile_x_m(i)), "%.2f") << "," << svg::number(f.py(z[i]), "%.2f") << " ";
    s << "'/>\n";
  };
  line("before", m.furrow_profile_before_z_m(), "stroke='#888' stroke-dasharray='5 3'");
  line("after", m.furrow_profile_after_z_m(), "stroke='#8a4b16' stroke-width='2'");
  // The tool: its path (furrow centre line) and the working depth below the surface.
  if (m.tool_path_x_m() >= f.x0 && m.tool_path_x_m() <= f.x1) {
    s << "<line class='tool-path' x1='" << f.px(m.tool_path_x_m()) << "' y1='" << f.top << "' x2='"
      << f.px(m.tool_path_x_m()) << "' y2='" << f.top + f.height
      << "' stroke='#1f4e9c' stroke-dasharray='2 3'/>\n";
    if (depth > 0 && m.surface_z_m() > 0)
      s << "<circle cx='" << f.px(m.tool_path_x_m()) << "' cy='" << f.py(m.surface_z_m() - depth)
        << "' r='4' fill='#1f4e9c'/><text x='" << f.px(m.tool_path_x_m()) + 8 << "' y='"
        << f.py(m.surface_z_m() - depth) + 4 << "' font-size='11' fill='#1f4e9c'>tool depth "
        << svg::number(depth * 1000) << " mm; travel into the page (+y)</text>\n";
  }
  axes(s, f, "x, lateral (mm)", "surface height z (mm)", 1000, 1000);
  s << "<text x='" << f.left
    << "' y='24' font-size='13'>Furrow cross-section: surface before "
       "(dashed) and after (solid), mean over y = "
    << svg::number(m.profile_y_lo_m() * 1000) << " .. " << svg::number(m.profile_y_hi_m() * 1000) << " mm</text>\n";
  s << "<text x='" << f.left << "' y='" << f.top + f.height + 56 << "' font-size='11'>"
    << esc(provenance(run)) << "</text>\n</svg>\n";
  return s.str();
}

namespace {

const v1::ParticleSection& section_of(const v1::Run& run, Section which) {
  return which == Section::kRunning ? run.summary().running_section()
                                    : run.summary().after_section();
}

}  // namespace

bool has_section(const v1::Run& run, Section which) {
  const v1::RunSummary& m = run.summary();
  return which == Section::kRunning ? m.has_running_section() && m.running_section().u_m_size() > 0
                                    : m.has_after_section() && m.after_section().u_m_size() > 0;
}

std::string particle_section_svg(const v1::Run& run, Section which) {
  const v1::RunSummary& m = run.summary();
  const v1::ParticleSection& c = section_of(run, which);
  const int n = c.u_m_size();
  if (n == 0 || c.z_m_size() != n || c.r_m_size() != n ||
      static_cast<int>(c.disturbed().size()) != n || c.tool_segments_m_size() % 4 != 0)
    throw std::invalid_argument("particle_section: section of run " + run.run_id() +
                                " is empty or inconsistent");
  double u0 = INFINITY, u1 = -INFINITY, z1 = -INFINITY;
  for (int i = 0; i < n; ++i) {
    u0 = std::min(u0, static_cast<double>(c.u_m(i) - c.r_m(i)));
    u1 = std::max(u1, static_cast<double>(c.u_m(i) + c.r_m(i)));
    z1 = std::max(z1, static_cast<double>(c.z_m(i) + c.r_m(i)));
  }
  for (int k = 0; k + 1 < c.tool_segments_m_size(); k += 2)
    z1 = std::max(z1, double{c.tool_segments_m(k + 1)});
  z1 = std::max(z1, m.surface_z_m());
  // Equal scales on both axes, so particles are circles and the tool is true to shape; the
  // bin floor (z = 0) at the bottom.
  Frame f{u0, u1, 0.0, z1 * 1.05};
  const double scale = std::min(720 / (f.x1 - f.x0), 420 / (f.y1 - f.y0));
  f.width = scale * (f.x1 - f.x0);
  f.height = scale * (f.y1 - f.y0);
  const bool running = which == Section::kRunning;
  const char* u_name = c.plane_axis() == 0 ? "y, along travel (mm)" : "x, lateral (mm)";
  std::ostringstream s;
  // At least 900 px wide: the two caption lines need it even when the slab is drawn narrow.
  s << open_svg(std::max(f.left + f.width + 30, 900.0), f.top + f.height + 90,
                std::string(running ? "Running section along the tool path, "
                                    : "Section across the furrow after the pass, ") +
                    provenance(run));
  s << "<rect x='" << f.left << "' y='" << f.top << "' width='" << f.width << "' height='"
    << f.height << "' fill='#ffffff'/>\n";
  int moved = 0;
  for (int i = 0; i < n; ++i) {
    const bool d = c.disturbed()[static_cast<std::size_t>(i)] == 1;
    moved += d ? 1 : 0;
    s << "<circle class='" << (d ? "disturbed" : "undisturbed") << "' cx='"
      << svg::number(f.px(c.u_m(i)), "%.2f") << "' cy='" << svg::number(f.py(c.z_m(i)), "%.2f") << "' r='"
      << svg::number(std::max(0.5, c.r_m(i) * scale), "%.2f") << "' fill='"
      << (d ? "#e8772e" : "#f4f1ea") << "' stroke='#9a8f80' stroke-width='0.4'/>\n";
  }
  // The trimmed surface before the pass, and the tool's outline in the slab's mid-plane.
  if (m.surface_z_m() > 0)
    s << "<line class='surface' x1='" << f.left << "' y1='" << f.py(m.surface_z_m()) << "' x2='"
      << f.left + f.width << "' y2='" << f.py(m.surface_z_m())
      << "' stroke='#555' stroke-dasharray='5 3'/>\n";
  if (c.tool_segments_m_size() > 0) {
    s << "<path class='tool' fill='none' stroke='#1f4e9c' stroke-width='2' d='";
    for (int k = 0; k + 3 < c.tool_segments_m_size(); k += 4)
      s << "M" << svg::number(f.px(c.tool_segments_m(k)), "%.2f") << ","
        << svg::number(f.py(c.tool_segments_m(k + 1)), "%.2f") << " L"
        << svg::number(f.px(c.tool_segments_m(k + 2)), "%.2f") << ","
        << svg::number(f.py(c.tool_segments_m(k + 3)), "%.2f") << " ";
    s << "'/>\n";
  }
  if (running && c.plane_axis() == 0)
    s << "<circle class='tool-tip' cx='" << f.px(c.tool_y_m()) << "' cy='" << f.py(c.tool_tip_z_m())
      << "' r='3' fill='#1f4e9c'/>\n";
  axes(s, f, u_name, "z, height (mm)", 1000, 1000);
  s << "<text x='" << f.left << "' y='16' font-size='13'>"
    << (running ? "Running section along the tool path"
                : "Section across the furrow after the pass")
    << ": slab " << (c.plane_axis() == 0 ? "x = " : "y = ") << svg::number(c.plane_m() * 1000) << " +- "
    << svg::number(c.half_thickness_m() * 1000) << " mm, t = " << svg::number(c.time_s(), "%.3f") << " s"
    << (running ? ", tool tip at y = " + svg::number(c.tool_y_m() * 1000) + " mm (blue)" : "")
    << "</text>\n";
  s << "<text x='" << f.left << "' y='32' font-size='12'>" << moved << " of " << n
    << " particles displaced more than " << svg::number(m.disturbed_threshold_m() * 1000)
    << " mm (orange); dashed: surface before the pass</text>\n";
  s << "<text x='" << f.left << "' y='" << f.top + f.height + 56 << "' font-size='11'>"
    << esc(provenance(run)) << "</text>\n</svg>\n";
  return s.str();
}

}  // namespace furrow::client
