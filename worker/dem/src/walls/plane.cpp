// Infinite plane through the body origin; particles on the side the normal points to.
#include <cmath>
#include <stdexcept>

#include "walls/analytic.h"

namespace furrow::dem {
namespace {

class Plane final : public Wall {
 public:
  explicit Plane(const Vec3& n) : n_(normalized(n)) {}
  void query(const Vec3& c, double radius, double range, std::vector<WallHit>& out) const override {
    const double d = dot(c, n_);
    const double gap = d - radius;
    if (gap < range) out.push_back({c - n_ * d, n_, gap, 0});
  }
  Aabb body_bounds() const override {
    return {{-detail::kHuge, -detail::kHuge, -detail::kHuge}, {detail::kHuge, detail::kHuge, detail::kHuge}};
  }
  std::string kind() const override { return "plane"; }

 private:
  Vec3 n_;
};

}  // namespace

std::unique_ptr<Wall> make_plane(const Vec3& normal) {
  const double l = norm(normal);
  if (!(l > 0) || !std::isfinite(l))
    throw std::invalid_argument("plane normal must be a finite non-zero vector");
  return std::make_unique<Plane>(normal);
}

}  // namespace furrow::dem
