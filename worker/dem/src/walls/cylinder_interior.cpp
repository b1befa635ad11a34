// Cylinder can interior: axis +z through the body origin, side wall from z = 0 to height
// (patch 0) and a bottom cap at z = 0 (patch 1); particles inside. The open top rim is not a
// contact feature (a particle above the can sees no wall).
#include <cmath>

#include "walls/analytic.h"

namespace furrow::dem {
namespace {

class CylinderInterior final : public Wall {
 public:
  CylinderInterior(double r, double h) : r_(r), h_(h) {}
  void query(const Vec3& c, double radius, double range, std::vector<WallHit>& out) const override {
    const double rho = std::sqrt(c.x * c.x + c.y * c.y);
    if (c.z >= 0 && c.z <= h_) {
      const double gap = r_ - rho - radius;
      if (gap < range) {
        const Vec3 er = rho > 0 ? Vec3{c.x / rho, c.y / rho, 0} : Vec3{1, 0, 0};
        out.push_back({Vec3{er.x * r_, er.y * r_, c.z}, -er, gap, 0});
      }
    }
    if (rho <= r_) {
      const double gap = c.z - radius;
      if (gap < range) out.push_back({{c.x, c.y, 0}, {0, 0, 1}, gap, 1});
    }
  }
  Aabb body_bounds() const override { return {{-r_, -r_, 0}, {r_, r_, h_}}; }
  std::string kind() const override { return "cylinder_interior"; }

 private:
  double r_, h_;
};

}  // namespace

std::unique_ptr<Wall> make_cylinder_interior(double radius, double height) {
  detail::require_positive(radius, "cylinder radius");
  detail::require_positive(height, "cylinder height");
  return std::make_unique<CylinderInterior>(radius, height);
}

}  // namespace furrow::dem
