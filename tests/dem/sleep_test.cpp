// Sleeping soil (ModelParams::sleep; docs/models.md "Sleeping soil"): a settled bed falls asleep
// and then stays bit for bit where it is; a ball dropped onto it wakes the balls it hits and only
// those near it, and they sleep again once it has settled; a lid pressed on it slowly wakes the
// layers it loads (the force wake rule); the same for one and two threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "furrow/dem/simulation.h"

using namespace furrow::dem;

namespace {

constexpr double kR = 0.005;  // 10 mm grains
constexpr int kSide = 6;      // a 6 x 6 x 6 stack

ModelParams soil() {
  ModelParams p;
  p.ball_ball.effective_modulus_pa = 1e6;
  p.ball_ball.normal_damping_ratio = 0.3;
  p.ball_wall = p.ball_ball;
  p.local_damping = 0.5;
  p.sleep.enabled = true;
  return p;
}

// A simple cubic stack in a box, its top centre under `drop_height` (0: no dropped ball).
Simulation& stack(Simulation& s, double drop_height) {
  for (int k = 0; k < kSide; ++k)
    for (int b = 0; b < kSide; ++b)
      for (int a = 0; a < kSide; ++a)
        s.add_particle({(2 * a + 1) * kR, (2 * b + 1) * kR, (2 * k + 1) * kR}, kR, 2650);
  if (drop_height > 0)  // above the stack's top ball at (2, 2), off centre so it stays on it
    s.add_particle({5 * kR + 1e-4, 5 * kR, 2 * kSide * kR + drop_height}, kR, 2650);
  s.add_wall(make_box_interior({0, 0, 0}, {2 * kSide * kR, 2 * kSide * kR, 1}, true), {}, {},
             s.params().ball_wall);
  return s;
}

std::vector<Vec3> positions(const Simulation& s) {
  std::vector<Vec3> x;
  for (std::size_t id = 0; id < s.size(); ++id) x.push_back(s.position(s.index_of(id)));
  return x;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

TEST(SleepingSoil, ASettledBedFallsAsleepAndStaysBitIdentical) {
  Simulation s(soil());
  stack(s, 0);
  const std::size_t n = s.size();
  std::size_t steps = 0;
  while (s.stats().asleep < n && steps < 20000) s.step(), ++steps;
  ASSERT_EQ(s.stats().asleep, n) << "the stack did not fall asleep in " << steps << " steps";
  const std::vector<Vec3> x0 = positions(s);
  const WallLoad floor0 = s.wall_load(0, {0, 0, 0});
  s.step(2000);
  EXPECT_EQ(s.stats().asleep, n);
  EXPECT_TRUE(same_bits(x0, positions(s)));
  // The box still carries the stack's weight: sleeping balls keep their wall contacts, and each
  // fell asleep with an unbalanced force under force_fraction of its weight, so the box's load
  // is the weight within that fraction.
  const WallLoad floor1 = s.wall_load(0, {0, 0, 0});
  EXPECT_EQ(floor0.force.z, floor1.force.z);
  const double weight = n * 2650 * 4.0 / 3 * 3.14159265358979 * kR * kR * kR * 9.81;
  EXPECT_NEAR(-floor1.force.z, weight, s.params().sleep.force_fraction * weight);
  // Any change made through the API wakes every ball.
  s.zero_velocities();
  s.step();
  EXPECT_EQ(s.stats().asleep, 0u);
}

struct Drop {
  std::size_t asleep_in_flight = 0, asleep_after_impact = 0, asleep_at_end = 0;
  double rise_near = 0;  // largest |dz| of a stack ball, from impact to the end
  std::vector<Vec3> end;
};

Drop drop(int threads) {
  omp_set_num_threads(threads);
  Simulation s(soil());
  stack(s, 0.05);
  const std::size_t n = s.size(), ball = n - 1;
  Drop d;
  // in flight: the stack settles and falls asleep while the ball falls (0.14 s for 50 mm at half
  // of g: local damping 0.5 in free fall)
  while (s.position(s.index_of(ball)).z > (2 * kSide + 1) * kR + 0.001) s.step();
  d.asleep_in_flight = s.stats().asleep;
  const std::vector<Vec3> before = positions(s);
  d.asleep_after_impact = n;  // the fewest asleep over the impact
  for (int k = 0; k < 500; ++k) {
    s.step();
    d.asleep_after_impact = std::min(d.asleep_after_impact, s.stats().asleep);
  }
  for (int k = 0; k < 20000 && s.stats().asleep < n; ++k) s.step();
  d.asleep_at_end = s.stats().asleep;
  d.end = positions(s);
  for (std::size_t id = 0; id + 1 < n; ++id)
    d.rise_near = std::max(d.rise_near, std::abs(d.end[id].z - before[id].z));
  return d;
}

TEST(SleepingSoil, ADroppedBallWakesWhatItHitsAndTheBedSleepsAgain) {
  const Drop d = drop(1);
  const std::size_t n_stack = kSide * kSide * kSide;
  EXPECT_EQ(d.asleep_in_flight, n_stack);  // the stack asleep, the falling ball awake
  EXPECT_LT(d.asleep_after_impact, n_stack);  // the impact woke the balls it hit ...
  EXPECT_GT(d.asleep_after_impact, n_stack / 2);  // ... and not the far ones, not yet
  EXPECT_EQ(d.asleep_at_end, n_stack + 1);  // all asleep again, the dropped ball too
  EXPECT_GT(d.rise_near, 0.0);  // the woken balls moved under the impact
}

// The force wake rule: a lid comes down onto the sleeping stack at a quarter of the sleep speed.
// It stirs only the balls within its skin (the top layer), which then press on the layer below
// too slowly to count as moving. With the rule the layers below wake as the push's force
// reaches them (a change of one weight, the derived threshold of an unbonded soil); without it
// they stay asleep under the load, a rigid floor for the top layer.
struct Lid {
  std::size_t asleep_before = 0, awake_below_top = 0;
  double lid_force = 0;  // N, on the lid at the end
};

Lid press(bool wake_on_force, bool sleep = true) {
  ModelParams p = soil();
  p.sleep.enabled = sleep;
  p.sleep.wake_on_force = wake_on_force;
  Simulation s(p);
  stack(s, 0);
  const std::size_t n = s.size();
  const double m = s.mass(0);
  const double kn = std::acos(-1.0) * kR * p.ball_ball.effective_modulus_pa / 2;
  const double u = 0.25 * 9.81 * std::sqrt(m / kn);  // a quarter of the derived sleep speed
  WallPose pose;
  pose.origin = {0, 0, 2 * kSide * kR + 3.5e-3};  // 3.5 mm above the stack's top
  WallMotion motion;
  motion.velocity = {0, 0, -u};
  const std::size_t lid = s.add_wall(make_plane({0, 0, -1}), pose, motion, p.ball_wall);
  Lid r;
  const double t_touch = 3.5e-3 / u;
  while (s.time() < 1.5e-3 / u) s.step();  // the lid 2 mm above: beyond every ball's skin
  r.asleep_before = s.stats().asleep;
  // on until the lid has come 0.1 mm below the stack's top (it then carries ~7 weights a top ball)
  while (s.time() < t_touch + 1e-4 / u) s.step();
  for (std::size_t id = 0; id < n; ++id) {
    const std::size_t i = s.index_of(id);
    if (s.position(i).z < (2 * kSide - 2) * kR && !s.asleep(i)) ++r.awake_below_top;
  }
  r.lid_force = s.wall_load(lid, {}).force.z;
  return r;
}

TEST(SleepingSoil, ASlowPushWakesTheLayersItLoads) {
  const std::size_t n = kSide * kSide * kSide;
  const Lid with = press(true), without = press(false), awake = press(false, false);
  EXPECT_EQ(with.asleep_before, n) << "the stack was not asleep before the lid arrived";
  EXPECT_EQ(without.asleep_before, n);
  EXPECT_GT(with.awake_below_top, kSide * kSide) << "the push did not wake the layers below";
  EXPECT_EQ(without.awake_below_top, 0u) << "without the rule nothing below the top layer wakes";
  // Each ball under the lid sleeps at most one threshold (its weight here) away from its
  // awake force, so the lid's load can be off by at most that times the top layer's count.
  const double bound = kSide * kSide * 2650 * 4.0 / 3 * std::acos(-1.0) * kR * kR * kR * 9.81;
  EXPECT_GT(awake.lid_force, 4 * bound) << "the lid does not load the stack";
  EXPECT_LT(std::abs(with.lid_force - awake.lid_force), bound);
  EXPECT_GT(std::abs(without.lid_force - awake.lid_force), bound) << "the rule makes no difference";
}

TEST(SleepingSoil, OneAndTwoThreadsGiveTheSameBits) {
  const Drop a = drop(1), b = drop(2);
  EXPECT_TRUE(same_bits(a.end, b.end));
  EXPECT_EQ(a.asleep_after_impact, b.asleep_after_impact);
}

}  // namespace
