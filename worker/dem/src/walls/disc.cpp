// Analytic bevelled disc (PHYSICS.md section 4): the solid of revolution of the meridian
// polygon (0,0) -> (Rf,0) -> (Rb,T) -> (0,T) about +z. Closest point of the centre's (rho, z)
// on the three boundary segments (the two rim vertices are the exact circular edges). The solid
// is convex, so there is one closest point: one contact per particle (patch 0), no double
// counting, and shear history carries smoothly from face to edge to bevel.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "walls/analytic.h"

namespace furrow::dem {
namespace {

struct P2 {
  double r, z;
};

// Unit outward normal of the bevel segment (Rf,0) -> (Rb,T) in the meridian plane.
P2 bevel_normal(double rf, double rb, double t) {
  const double len = std::hypot(t, rf - rb);
  return {t / len, (rf - rb) / len};
}
// True when a sphere at radial distance rho and height z is out of range of the bounding
// cylinder (radius rmax, 0 <= z <= t): both walls cull with it.
bool beyond_bounds(double rho, double z, double rmax, double t, double radius, double range) {
  return rho - rmax - radius >= range || -z - radius >= range || z - t - radius >= range;
}
// Closest point to q on the segment a -> b.
P2 closest_on_segment(const P2& a, const P2& b, const P2& q) {
  const double ex = b.r - a.r, ez = b.z - a.z;
  const double u =
      std::clamp(((q.r - a.r) * ex + (q.z - a.z) * ez) / (ex * ex + ez * ez), 0.0, 1.0);
  return {a.r + u * ex, a.z + u * ez};
}

class Disc final : public Wall {
 public:
  Disc(double rf, double rb, double t)
      : v_{{0, 0}, {rf, 0}, {rb, t}, {0, t}},
        bevel_n_(bevel_normal(rf, rb, t)),
        t_(t),
        rmax_(std::max(rf, rb)) {}
  void query(const Vec3& c, double radius, double range, std::vector<WallHit>& out) const override {
    const double rho = std::sqrt(c.x * c.x + c.y * c.y);
    if (beyond_bounds(rho, c.z, rmax_, t_, radius, range)) return;
    const Vec3 er = rho > 0 ? Vec3{c.x / rho, c.y / rho, 0} : Vec3{1, 0, 0};
    const P2 q{rho, c.z};
    const P2 seg_n[3] = {{0, -1}, bevel_n_, {0, 1}};
    double best = 1e300;
    P2 bp{0, 0};
    int bs = 0;
    for (int s = 0; s < 3; ++s) {
      const P2 p = closest_on_segment(v_[s], v_[s + 1], q);
      const double d2 = (q.r - p.r) * (q.r - p.r) + (q.z - p.z) * (q.z - p.z);
      if (d2 < best) {
        best = d2;
        bp = p;
        bs = s;
      }
    }
    const double dist = std::sqrt(best);
    const double rim = v_[1].r + (v_[2].r - v_[1].r) * std::clamp(q.z / t_, 0.0, 1.0);
    const bool inside = q.z > 0 && q.z < t_ && q.r < rim;
    const Vec3 p3{er.x * bp.r, er.y * bp.r, bp.z};
    Vec3 n3;
    double gap;
    if (inside || dist == 0) {
      n3 = er * seg_n[bs].r + Vec3{0, 0, seg_n[bs].z};
      gap = (inside ? -dist : 0.0) - radius;
    } else {
      n3 = (c - p3) / dist;
      gap = dist - radius;
    }
    if (gap < range) out.push_back({p3, n3, gap, 0});
  }
  Aabb body_bounds() const override { return {{-rmax_, -rmax_, 0}, {rmax_, rmax_, t_}}; }
  std::string kind() const override { return "disc"; }

 private:
  P2 v_[4];
  P2 bevel_n_;
  double t_, rmax_;
};

// The bevel alone: the lateral surface of the truncated cone, (Rf,0) -> (Rb,T), open at both
// ends and touched from either side (PFC 5's "wall generate cone" without caps is such a
// surface). One segment, so one closest point and one contact per particle.
class ConeBand final : public Wall {
 public:
  ConeBand(double rf, double rb, double t)
      : a_{rf, 0}, b_{rb, t}, n_(bevel_normal(rf, rb, t)), t_(t), rmax_(std::max(rf, rb)) {}
  void query(const Vec3& c, double radius, double range, std::vector<WallHit>& out) const override {
    const double rho = std::sqrt(c.x * c.x + c.y * c.y);
    if (beyond_bounds(rho, c.z, rmax_, t_, radius, range)) return;
    const Vec3 er = rho > 0 ? Vec3{c.x / rho, c.y / rho, 0} : Vec3{1, 0, 0};
    const P2 p = closest_on_segment(a_, b_, {rho, c.z});
    const Vec3 p3{er.x * p.r, er.y * p.r, p.z};
    const double dist = norm(c - p3);
    const double gap = dist - radius;
    if (gap >= range) return;
    // On the surface itself (dist 0): the outer normal, so the particle is pushed outwards.
    const Vec3 n3 = dist > 0 ? (c - p3) / dist : er * n_.r + Vec3{0, 0, n_.z};
    out.push_back({p3, n3, gap, 0});
  }
  Aabb body_bounds() const override { return {{-rmax_, -rmax_, 0}, {rmax_, rmax_, t_}}; }
  std::string kind() const override { return "cone_band"; }

 private:
  P2 a_, b_, n_;
  double t_, rmax_;
};

}  // namespace

std::unique_ptr<Wall> make_cone_band(double face_radius, double back_radius, double thickness) {
  detail::require_positive(face_radius, "cone band face_radius");
  detail::require_positive(back_radius, "cone band back_radius");
  detail::require_positive(thickness, "cone band thickness");
  return std::make_unique<ConeBand>(face_radius, back_radius, thickness);
}

std::unique_ptr<Wall> make_disc(double face_radius, double back_radius, double thickness) {
  detail::require_positive(face_radius, "disc face_radius");
  detail::require_positive(back_radius, "disc back_radius");
  detail::require_positive(thickness, "disc thickness");
  return std::make_unique<Disc>(face_radius, back_radius, thickness);
}

}  // namespace furrow::dem
