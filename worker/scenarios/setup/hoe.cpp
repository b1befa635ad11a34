// Parametric hoe opener: convex closed parts (point, wings, boot, chutes, cups), each an
// outward-oriented hexahedron; parts touch or overlap without sharing vertices, so the whole
// triangle soup welds into closed 2-manifold shells (hoe.h).
#include "furrow/scenarios/hoe.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "furrow/dem/mesh_io.h"
#include "furrow/scenarios/ranges.h"

namespace furrow::scenarios {
namespace {

using dem::Triangle;
using dem::Vec3;
constexpr double kDeg = std::numbers::pi / 180.0;

// Hexahedron from bottom quad v[0..3] and top quad v[4..7] (v[i+4] above v[i]); each quad
// face becomes two triangles, oriented outward using the body centroid (parts are convex).
void add_hex(std::vector<Triangle>& out, const std::array<Vec3, 8>& v) {
  Vec3 c;
  for (const Vec3& p : v) c += p;
  c = c / 8.0;
  const int faces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  for (const auto& f : faces) {
    const Vec3 a = v[f[0]], b = v[f[1]], cc = v[f[2]], d = v[f[3]];
    const Vec3 fc = (a + b + cc + d) / 4.0;
    const Vec3 n = cross(b - a, cc - a) + cross(cc - a, d - a);
    if (dot(n, fc - c) >= 0) {
      out.push_back({a, b, cc});
      out.push_back({a, cc, d});
    } else {
      out.push_back({a, cc, b});
      out.push_back({a, d, cc});
    }
  }
}

void add_box(std::vector<Triangle>& out, const Vec3& lo, const Vec3& hi) {
  add_hex(out, {Vec3{lo.x, lo.y, lo.z}, Vec3{hi.x, lo.y, lo.z}, Vec3{hi.x, hi.y, lo.z},
                Vec3{lo.x, hi.y, lo.z}, Vec3{lo.x, lo.y, hi.z}, Vec3{hi.x, lo.y, hi.z},
                Vec3{hi.x, hi.y, hi.z}, Vec3{lo.x, hi.y, hi.z}});
}

void check(bool ok, const std::string& field, const std::string& range) {
  if (!ok) throw std::invalid_argument("tool.hoe." + field + " must be " + range);
}

}  // namespace

std::vector<std::string> hoe_preset_names() {
  return {"single_shoot_spread", "double_shoot_side_band", "double_shoot_paired_row",
          "triple_shoot"};
}

HoeTool hoe_preset(const std::string& name) {
  HoeTool h;
  h.preset = name;
  h.point_height_m = 0.10;  // not given: soil reached 95.5 mm at "only the top of the point"
  h.rake_deg = 84;          // "close to vertical (84 deg)"
  h.wing_sweep_deg = 45;    // not given
  h.wing_tilt_deg = 0;      // only the spread opener's wings are "tilted up"
  if (name == "single_shoot_spread") {
    h.point_width_m = 0.0254;
    h.rake_deg = 90 - 9.5;                   // "angled back 9.5 deg from vertical"
    h.wing_left_m = h.wing_right_m = 0.038;  // total working width 25.4 + 2 x 38 = 101.4 mm
    h.wing_tilt_deg = 10;                    // "tilted up": angle not given
  } else if (name == "double_shoot_side_band") {
    h.point_width_m = 0.019;
    h.wing_left_m = 0;
    h.wing_right_m = 0.0381;
    h.chute_right = true;
  } else if (name == "double_shoot_paired_row") {
    h.point_width_m = 0.019;
    h.wing_left_m = h.wing_right_m = 0.0381;  // "total wing width 76.2 mm" read as 2 x 38.1
    h.cups = true;
  } else if (name == "triple_shoot") {
    h.point_width_m = 0.019;  // not given; grouped with the 76.2 mm double-wing openers
    h.wing_left_m = 0.034;    // "one slightly smaller than the other": 34 mm assumed
    h.wing_right_m = 0.0381;
    h.chute_right = true;  // seed chute behind one wing; the liquid tube is hidden
  } else {
    throw std::invalid_argument("hoe preset '" + name +
                                "' unknown; valid names: single_shoot_spread, "
                                "double_shoot_side_band, double_shoot_paired_row, triple_shoot");
  }
  return h;
}

OpenerGeometry build_opener(const HoeTool& h) {
  using namespace ranges;
  check(kHoePointWidthM.contains(h.point_width_m), "point_width_m", kHoePointWidthM.text("m"));
  check(kHoeRakeDeg.contains(h.rake_deg), "rake_deg", kHoeRakeDeg.text("deg"));
  check(kHoePointHeightM.contains(h.point_height_m), "point_height_m", kHoePointHeightM.text("m"));
  check(h.point_length_m > 0.005 && h.point_length_m < 0.3, "point_length_m", "in (0.005, 0.3) m");
  check(kHoeWingWidthM.contains(h.wing_left_m), "wing_left_m", kHoeWingWidthM.text("m"));
  check(kHoeWingWidthM.contains(h.wing_right_m), "wing_right_m", kHoeWingWidthM.text("m"));
  check(kHoeWingSweepDeg.contains(h.wing_sweep_deg), "wing_sweep_deg",
        kHoeWingSweepDeg.text("deg"));
  check(kHoeWingTiltDeg.contains(h.wing_tilt_deg), "wing_tilt_deg", kHoeWingTiltDeg.text("deg"));
  check(h.wing_chord_m > 0.005 && h.wing_chord_m < 0.2, "wing_chord_m", "in (0.005, 0.2) m");
  check(h.wing_thickness_m > 0.001 && h.wing_thickness_m < 0.05, "wing_thickness_m",
        "in (0.001, 0.05) m");
  check(h.boot_height_m >= 0 && h.boot_height_m < 0.5, "boot_height_m", "in [0, 0.5) m");
  check(h.boot_length_m > 0.005 && h.boot_length_m < 0.3, "boot_length_m", "in (0.005, 0.3) m");

  OpenerGeometry g;
  const double w = h.point_width_m, hp = h.point_height_m, lp = h.point_length_m;
  const double back = hp / std::tan(h.rake_deg * kDeg);  // the top is this far behind the tip
  // Point: bottom rectangle at z = 0 from the tip (y = 0) back lp; top shifted back by `back`.
  add_hex(g.triangles, {Vec3{-w / 2, 0, 0}, Vec3{w / 2, 0, 0}, Vec3{w / 2, -lp, 0},
                        Vec3{-w / 2, -lp, 0}, Vec3{-w / 2, -back, hp}, Vec3{w / 2, -back, hp},
                        Vec3{w / 2, -back - lp, hp}, Vec3{-w / 2, -back - lp, hp}});
  // Boot: 2 mm narrower than the point (no coplanar side faces), front 2 mm behind the point's
  // top front edge, bottom embedded 5 mm into the point.
  if (h.boot_height_m > 0) {
    const double bw = std::max(0.002, w - 0.002);
    add_box(g.triangles, {-bw / 2, -back - 0.002 - h.boot_length_m, hp - 0.005},
            {bw / 2, -back - 0.002, hp + h.boot_height_m});
  }
  // Wings: root flush with the point side at x = +-w/2, leading edge 5 mm behind the tip,
  // swept back by wing_sweep_deg, bottom in the point's bottom plane at the leading edge and
  // rising towards the trailing edge by wing_tilt_deg ("tilted up").
  const double sweep = std::tan(h.wing_sweep_deg * kDeg), c = h.wing_chord_m,
               rise = c * std::tan(h.wing_tilt_deg * kDeg), tw = h.wing_thickness_m;
  const double le0 = -0.005;
  auto wing = [&](double side, double span) {
    if (span <= 0) return;
    const double xr = side * w / 2, xt = side * (w / 2 + span);
    const double yr = le0, yt = le0 - span * sweep;
    add_hex(g.triangles, {Vec3{xr, yr, 0}, Vec3{xt, yt, 0}, Vec3{xt, yt - c, rise},
                          Vec3{xr, yr - c, rise}, Vec3{xr, yr, tw}, Vec3{xt, yt, tw},
                          Vec3{xt, yt - c, rise + tw}, Vec3{xr, yr - c, rise + tw}});
    // Trailing edge at lateral position x: y = le0 - |x - xr| sweep - c.
    auto te = [&](double x) { return le0 - std::abs(x - xr) * sweep - c; };
    const double xc = side * (w / 2 + span / 2), half = std::min(0.0075, span / 2 - 0.001);
    if ((side > 0 ? h.chute_right : h.chute_left) && half > 0.001) {
      const double ymax = std::min(te(xc - half), te(xc + half)) - 0.002;
      add_box(g.triangles, {xc - half, ymax - 0.015, rise + tw}, {xc + half, ymax, hp});
    }
    if (h.cups && half > 0.001) {
      const double ymax = std::min(te(xc - half), te(xc + half)) - 0.002;
      add_box(g.triangles, {xc - half, ymax - 0.02, rise + tw + 0.005}, {xc + half, ymax, 0.08});
    }
  };
  wing(+1, h.wing_right_m);
  wing(-1, h.wing_left_m);
  g.point_height_m = hp;
  g.working_width_m = w + h.wing_left_m + h.wing_right_m;
  g.assumptions = {
      "point length along travel " + std::to_string(lp) + " m (not given)",
      "point height " + std::to_string(hp) +
          " m (not given: >= 95.5 mm soil rise on the paired-row point)",
      "wing chord " + std::to_string(c) + " m, thickness " + std::to_string(tw) + " m, sweep " +
          std::to_string(h.wing_sweep_deg) + " deg, lift " + std::to_string(h.wing_tilt_deg) +
          " deg (not given)",
      "boot " + std::to_string(h.boot_height_m) + " m high, " + std::to_string(h.boot_length_m) +
          " m long, 2 mm narrower than the point (not given)",
      "chutes 15 x 15 mm behind the wing up to the point top; cups 15 x 20 mm, 5 mm above the wing "
      "top (not given)"};
  return g;
}

MeshCheck check_closed_outward(const std::vector<Triangle>& tris) {
  MeshCheck m;
  // Weld by rounding to 1e-9 m, count directed edges: closed and consistently oriented means
  // every directed edge (a, b) has exactly one partner (b, a).
  std::map<std::tuple<long long, long long, long long>, int> ids;
  auto id = [&ids](const Vec3& v) {
    const auto key =
        std::make_tuple(std::llround(v.x * 1e9), std::llround(v.y * 1e9), std::llround(v.z * 1e9));
    auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    const int n = static_cast<int>(ids.size());
    ids.emplace(key, n);
    return n;
  };
  std::map<std::pair<int, int>, int> directed;
  std::vector<std::array<int, 3>> tid;
  double vol = 0;
  for (const Triangle& t : tris) {
    const int a = id(t.a), b = id(t.b), c = id(t.c);
    tid.push_back({a, b, c});
    ++directed[{a, b}];
    ++directed[{b, c}];
    ++directed[{c, a}];
    vol += dot(t.a, cross(t.b, t.c)) / 6.0;
  }
  // Shells: connected components over shared vertices; each must enclose positive volume.
  std::vector<int> parent(ids.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&parent](int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  for (const auto& t : tid) {
    parent[static_cast<std::size_t>(find(t[1]))] = find(t[0]);
    parent[static_cast<std::size_t>(find(t[2]))] = find(t[0]);
  }
  std::map<int, double> shell_vol;
  for (std::size_t k = 0; k < tris.size(); ++k)
    shell_vol[find(tid[k][0])] += dot(tris[k].a, cross(tris[k].b, tris[k].c)) / 6.0;
  bool all_positive = !shell_vol.empty();
  for (const auto& [s, v] : shell_vol) all_positive = all_positive && v > 0;
  std::size_t open = 0;
  for (const auto& [e, n] : directed) {
    auto it = directed.find({e.second, e.first});
    if (n != 1 || it == directed.end() || it->second != 1) ++open;
  }
  m.open_edges = open;
  m.closed = open == 0 && !tris.empty();
  m.volume_m3 = vol;
  m.outward = all_positive;
  return m;
}

std::string to_stl(const std::vector<Triangle>& tris, const std::string& name, double unit_m) {
  return dem::format_stl(tris, dem::StlFormat::kAscii, unit_m, name);
}

}  // namespace furrow::scenarios
