// Box interior [lo, hi] (particles inside): each face a separate patch; a face acts only where
// the centre projects onto it, so concave corners give one contact per face (different normals,
// correct) and nothing is counted twice.
#include <stdexcept>

#include "walls/analytic.h"

namespace furrow::dem {
namespace {

class BoxInterior final : public Wall {
 public:
  BoxInterior(const Vec3& lo, const Vec3& hi, bool open_top) : lo_(lo), hi_(hi), open_top_(open_top) {}
  void query(const Vec3& c, double radius, double range, std::vector<WallHit>& out) const override {
    const double cl[3] = {c.x, c.y, c.z};
    const double lo[3] = {lo_.x, lo_.y, lo_.z}, hi[3] = {hi_.x, hi_.y, hi_.z};
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, d = (a + 2) % 3;
      if (cl[b] < lo[b] || cl[b] > hi[b] || cl[d] < lo[d] || cl[d] > hi[d]) continue;
      for (int side = 0; side < 2; ++side) {
        if (open_top_ && a == 2 && side == 1) continue;
        const double dist = side == 0 ? cl[a] - lo[a] : hi[a] - cl[a];
        const double gap = dist - radius;
        if (gap >= range) continue;
        double pt[3] = {cl[0], cl[1], cl[2]};
        pt[a] = side == 0 ? lo[a] : hi[a];
        double nn[3] = {0, 0, 0};
        nn[a] = side == 0 ? 1.0 : -1.0;
        out.push_back({{pt[0], pt[1], pt[2]}, {nn[0], nn[1], nn[2]}, gap,
                       static_cast<std::uint32_t>(2 * a + side)});
      }
    }
  }
  Aabb body_bounds() const override { return {lo_, hi_}; }
  std::string kind() const override { return "box_interior"; }

 private:
  Vec3 lo_, hi_;
  bool open_top_;
};

}  // namespace

std::unique_ptr<Wall> make_box_interior(const Vec3& lo, const Vec3& hi, bool open_top) {
  detail::require_positive(hi.x - lo.x, "box hi.x - lo.x");
  detail::require_positive(hi.y - lo.y, "box hi.y - lo.y");
  detail::require_positive(hi.z - lo.z, "box hi.z - lo.z");
  return std::make_unique<BoxInterior>(lo, hi, open_top);
}

}  // namespace furrow::dem
