// Solid block centred on the body origin (particles outside). Convex: one closest point, so
// one contact per particle (patch 0) and history carries across faces, edges and corners.
#include <algorithm>
#include <cmath>

#include "walls/analytic.h"

namespace furrow::dem {
namespace {

class Block final : public Wall {
 public:
  explicit Block(const Vec3& h) : h_(h) {}
  void query(const Vec3& c, double radius, double range, std::vector<WallHit>& out) const override {
    const Vec3 p{std::clamp(c.x, -h_.x, h_.x), std::clamp(c.y, -h_.y, h_.y),
                 std::clamp(c.z, -h_.z, h_.z)};
    const Vec3 d = c - p;
    const double dist = norm(d);
    if (dist > 0) {
      const double gap = dist - radius;
      if (gap < range) out.push_back({p, d / dist, gap, 0});
      return;
    }
    // centre inside the block: push out through the nearest face
    const double depth[3] = {h_.x - std::abs(c.x), h_.y - std::abs(c.y), h_.z - std::abs(c.z)};
    const int a = depth[0] <= depth[1] && depth[0] <= depth[2] ? 0 : (depth[1] <= depth[2] ? 1 : 2);
    double cc[3] = {c.x, c.y, c.z}, hh[3] = {h_.x, h_.y, h_.z}, nn[3] = {0, 0, 0};
    const double s = cc[a] >= 0 ? 1.0 : -1.0;
    cc[a] = s * hh[a];
    nn[a] = s;
    out.push_back({{cc[0], cc[1], cc[2]}, {nn[0], nn[1], nn[2]}, -depth[a] - radius, 0});
  }
  Aabb body_bounds() const override { return {-h_, h_}; }
  std::string kind() const override { return "block"; }

 private:
  Vec3 h_;
};

}  // namespace

std::unique_ptr<Wall> make_block(const Vec3& half_extents) {
  detail::require_positive(half_extents.x, "block half_extents.x");
  detail::require_positive(half_extents.y, "block half_extents.y");
  detail::require_positive(half_extents.z, "block half_extents.z");
  return std::make_unique<Block>(half_extents);
}

}  // namespace furrow::dem
