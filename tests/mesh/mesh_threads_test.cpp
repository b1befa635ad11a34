// Mesh walls under OpenMP: a falling bed inside an STL container with an STL block tool moving
// through it gives bit-identical particle states and wall loads with 1 and 2 threads (the mesh
// query is read-only apart from per-thread scratch space).
#include <gtest/gtest.h>
#include <omp.h>

#include "furrow/dem/mesh_io.h"
#include "furrow/dem/simulation.h"

namespace furrow::dem {
namespace {

struct Result {
  std::vector<Vec3> x, v;
  Vec3 tool_force, bin_force;
};

Result run(int threads) {
  omp_set_num_threads(threads);
  ModelParams p;
  p.ball_ball.effective_modulus_pa = 5e6;
  p.ball_ball.normal_damping_ratio = 0.2;
  p.ball_wall = p.ball_ball;
  Simulation sim(p);
  const double r = 0.004, s = 0.0085;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 4; ++k)
        sim.add_particle(
            {0.014 + s * i + 1e-4 * (j % 3), 0.01 + s * j, 0.0045 + s * k + 1e-4 * (i % 2)}, r,
            2650);
  sim.add_wall(make_mesh(box_triangles({0, 0, 0}, {0.1, 0.08, 0.1}, true), {.container = true}),
               WallPose{}, WallMotion{}, p.ball_wall);
  WallMotion m;
  m.velocity = {0.5, 0, 0};
  const std::size_t tool =
      sim.add_wall(make_mesh(box_triangles({-0.003, -0.02, -0.02}, {0.003, 0.02, 0.02}, false)),
                   WallPose{{0.004, 0.04, 0.03}}, m, p.ball_wall);
  sim.step(1500);  // 0.024 s: the bed lands, the tool has met it
  Result res;
  for (std::size_t i = 0; i < sim.size(); ++i) {
    const std::size_t k = sim.index_of(i);
    res.x.push_back(sim.position(k));
    res.v.push_back(sim.velocity(k));
  }
  res.tool_force = sim.wall_load(tool, {}).force;
  res.bin_force = sim.wall_load(0, {}).force;
  return res;
}

TEST(MeshThreads, OneAndTwoThreadsGiveBitIdenticalResults) {
  const Result a = run(1), b = run(2);
  ASSERT_EQ(a.x.size(), b.x.size());
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    EXPECT_EQ(a.x[i], b.x[i]) << i;
    EXPECT_EQ(a.v[i], b.v[i]) << i;
  }
  EXPECT_EQ(a.tool_force, b.tool_force);
  EXPECT_EQ(a.bin_force, b.bin_force);
  // Not vacuous: the bed rests on the bin floor and the tool is pushing particles.
  EXPECT_GT(norm(a.bin_force), 0.0);
  EXPECT_GT(norm(a.tool_force), 0.0);
}

}  // namespace
}  // namespace furrow::dem
