#include "furrow/scenarios/measure.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace furrow::scenarios {

std::string EdgeRule::label() const {
  std::ostringstream o;
  if (percentile > 0)
    o << "p" << percentile;
  else
    o << "k" << min_neighbours << "_r" << radius_d << "d";
  return o.str();
}

std::vector<bool> disturbed(const Snapshot& a, const Snapshot& b, double thr) {
  std::vector<bool> m(a.positions.size(), false);
  for (std::size_t i = 0; i < m.size() && i < b.positions.size(); ++i)
    m[i] = norm(b.positions[i] - a.positions[i]) > thr;
  return m;
}

namespace {

// Edge of one side: candidates are indices of disturbed particles in the slice on that side,
// `pool` all disturbed particles near the slice (for neighbour counts).
double side_edge(const Snapshot& s, const std::vector<std::size_t>& cand,
                 const std::vector<std::size_t>& pool, double x_f, const EdgeRule& rule, double d) {
  if (cand.empty()) return 0;
  std::vector<std::pair<double, std::size_t>> dist;
  for (std::size_t i : cand) dist.emplace_back(std::abs(s.positions[i].x - x_f), i);
  std::sort(dist.begin(), dist.end(), [](auto& a, auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  });
  if (rule.percentile > 0) {
    // Nearest-rank percentile of the distances (ascending order).
    const std::size_t n = dist.size();
    const auto rank =
        static_cast<std::size_t>(std::ceil(rule.percentile / 100.0 * static_cast<double>(n)));
    const std::size_t k = std::clamp<std::size_t>(rank, 1, n);
    return dist[n - k].first;
  }
  const double r2 = (rule.radius_d * d) * (rule.radius_d * d);
  for (const auto& [dx, i] : dist) {
    int nb = 0;
    for (std::size_t j : pool) {
      if (j == i) continue;
      const dem::Vec3 e = s.positions[j] - s.positions[i];
      if (dot(e, e) <= r2 && ++nb >= rule.min_neighbours) break;
    }
    if (nb >= rule.min_neighbours) return dx;
  }
  return 0;
}

}  // namespace

ThrowResult lateral_throw(const Snapshot& s, const std::vector<bool>& moved, const ThrowSettings& t,
                          const EdgeRule& rule) {
  ThrowResult out;
  const double d = t.particle_diameter_m;
  const double reach = rule.radius_d * d;
  for (double ys : t.stations_y_m) {
    std::vector<std::size_t> left, right, pool;
    for (std::size_t i = 0; i < s.positions.size(); ++i) {
      if (!moved[i]) continue;
      const dem::Vec3& p = s.positions[i];
      const double dy = std::abs(p.y - ys);
      if (dy <= t.slice_thickness_m / 2 + reach) pool.push_back(i);
      if (dy > t.slice_thickness_m / 2) continue;
      (p.x >= t.furrow_x_m ? right : left).push_back(i);
    }
    out.station_y_m.push_back(ys);
    out.left_m.push_back(side_edge(s, left, pool, t.furrow_x_m, rule, d));
    out.right_m.push_back(side_edge(s, right, pool, t.furrow_x_m, rule, d));
  }
  const auto n = static_cast<double>(out.station_y_m.size());
  if (n > 0) {
    for (std::size_t k = 0; k < out.left_m.size(); ++k) {
      out.left_m_mean += out.left_m[k] / n;
      out.right_m_mean += out.right_m[k] / n;
    }
    out.total_m_mean = out.left_m_mean + out.right_m_mean;
  }
  return out;
}

Profile surface_change(const Snapshot& a, const Snapshot& b, double x_lo, double x_hi, double y_lo,
                       double y_hi, double bin) {
  Profile p;
  const int nx = std::max(1, static_cast<int>(std::floor((x_hi - x_lo) / bin)));
  const int ny = std::max(1, static_cast<int>(std::floor((y_hi - y_lo) / bin)));
  auto tops = [&](const Snapshot& s) {
    std::vector<double> top(static_cast<std::size_t>(nx * ny), -INFINITY);
    for (std::size_t i = 0; i < s.positions.size(); ++i) {
      const dem::Vec3& q = s.positions[i];
      const int ix = static_cast<int>(std::floor((q.x - x_lo) / bin));
      const int iy = static_cast<int>(std::floor((q.y - y_lo) / bin));
      if (ix < 0 || ix >= nx || iy < 0 || iy >= ny) continue;
      double& t = top[static_cast<std::size_t>(ix * ny + iy)];
      t = std::max(t, q.z + s.radii[i]);
    }
    return top;
  };
  const auto ta = tops(a), tb = tops(b);
  for (int ix = 0; ix < nx; ++ix) {
    double sum = 0;
    int cnt = 0;
    for (int iy = 0; iy < ny; ++iy) {
      const std::size_t k = static_cast<std::size_t>(ix * ny + iy);
      if (std::isfinite(ta[k])) {
        sum += (std::isfinite(tb[k]) ? tb[k] : 0.0) - ta[k];
        ++cnt;
      }
    }
    p.x_m.push_back(x_lo + (ix + 0.5) * bin);
    p.dz_m.push_back(cnt > 0 ? sum / cnt : 0.0);
  }
  return p;
}

std::vector<double> surface_rise_ahead(const Snapshot& before, const Snapshot& now, double x_lo,
                                       double x_hi, double y_front, double bin, int bins) {
  std::vector<double> rise;
  rise.reserve(static_cast<std::size_t>(std::max(0, bins)));
  for (int k = 0; k < bins; ++k) {
    const double y0 = y_front + k * bin;
    const Profile p = surface_change(before, now, x_lo, x_hi, y0, y0 + bin, bin);
    double sum = 0;
    for (double dz : p.dz_m) sum += dz;
    rise.push_back(p.dz_m.empty() ? 0.0 : sum / static_cast<double>(p.dz_m.size()));
  }
  return rise;
}

double disturbed_area(const Snapshot& a, const std::vector<bool>& moved, double y_lo, double y_hi,
                      double solid_fraction) {
  double v = 0;
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    if (!moved[i] || a.positions[i].y < y_lo || a.positions[i].y > y_hi) continue;
    const double r = a.radii[i];
    v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  if (!(y_hi > y_lo) || !(solid_fraction > 0)) return 0;
  return v / ((y_hi - y_lo) * solid_fraction);
}

}  // namespace furrow::scenarios
