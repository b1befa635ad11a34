// Engine API behaviour: validation errors name the field and range, stable ids survive the
// spatial sort and are compacted by remove_particles, describe() lists every parameter.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "furrow/dem/simulation.h"

using namespace furrow::dem;

namespace {
std::string error_of(const ModelParams& p) {
  try {
    Simulation s(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(EngineApi, ValidationNamesFieldAndRange) {
  ModelParams p;
  p.ball_ball.dashpot_mode = 4;
  EXPECT_NE(error_of(p).find("ball_ball.dashpot_mode must be in 0..3"), std::string::npos);
  p = ModelParams{};
  p.local_damping = 1.5;
  EXPECT_NE(error_of(p).find("local_damping must be in [0, 1)"), std::string::npos);
  p = ModelParams{};
  p.ball_wall.effective_modulus_pa = -1;
  EXPECT_NE(error_of(p).find("ball_wall.effective_modulus_pa"), std::string::npos);
  Simulation s(ModelParams{});
  EXPECT_THROW(s.add_particle({0, 0, 0}, 0.0, 2650), std::invalid_argument);
  EXPECT_THROW(s.install_bonds(), std::invalid_argument);  // bond modulus 0
}

TEST(EngineApi, StableIdsAcrossSortAndRemoval) {
  ModelParams p;
  p.gravity = {0, 0, 0};
  Simulation s(p);
  for (int k = 9; k >= 0; --k) s.add_particle({0.01 * k, 0.001 * k, 0}, 0.002, 2650);
  s.step(3);  // sorts into cell order
  for (std::size_t id = 0; id < 10; ++id)
    EXPECT_DOUBLE_EQ(s.position(s.index_of(id)).x, 0.01 * (9 - static_cast<double>(id)));
  s.remove_particles([](const Vec3& x, double) { return x.x > 0.045; });  // drops ids 0..4
  ASSERT_EQ(s.size(), 5u);
  for (std::size_t id = 0; id < 5; ++id) {
    EXPECT_EQ(s.id(s.index_of(id)), id);
    EXPECT_DOUBLE_EQ(s.position(s.index_of(id)).x, 0.01 * (4 - static_cast<double>(id)));
  }
}

TEST(EngineApi, DescribeListsParameters) {
  const std::string d = describe(ModelParams{});
  for (const char* k :
       {"ball_ball.effective_modulus_pa", "ball_wall.friction", "bond.moment_factor",
        "rolling.coefficient", "local_damping", "timestep_safety", "skin_fraction"})
    EXPECT_NE(d.find(k), std::string::npos) << k;
}
