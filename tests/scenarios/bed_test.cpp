// Bed preparation: deterministic from its inputs, cached by content hash, bit-identical reuse.
#include "furrow/scenarios/bed.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <thread>

#include "scenario_support.h"

namespace furrow::scenarios {
namespace {

Bed small_bed(std::uint64_t seed) {
  Bed b;
  b.soil = sandy_loam(0.01);
  b.bin_width_m = 0.08;
  b.bin_length_m = 0.08;
  b.bin_height_m = 0.1;
  b.bed_depth_m = 0.04;
  b.seed = seed;
  return b;
}

bool identical(const BedState& a, const BedState& b) {
  if (a.positions.size() != b.positions.size()) return false;
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    if (!(a.positions[i] == b.positions[i]) || a.radii[i] != b.radii[i]) return false;
  return a.surface_z_m == b.surface_z_m;
}

TEST(Bed, DeterministicAndCached) {
  const Bed b = small_bed(7);
  const auto dir = testing::cache_dir("bed_test");
  const BedState a1 = prepare_bed(b, {});
  std::filesystem::remove(dir / ("bed-" + a1.hash + ".bin"));
  const BedState c1 = prepare_bed(b, dir);  // prepared again (not cached yet), then written
  ASSERT_GT(a1.positions.size(), 50u);
  EXPECT_TRUE(a1.settled);
  EXPECT_FALSE(c1.from_cache);
  EXPECT_TRUE(identical(a1, c1));  // bit-identical preparation
  EXPECT_EQ(a1.hash, c1.hash);
  const BedState c2 = prepare_bed(b, dir);
  EXPECT_TRUE(c2.from_cache);
  EXPECT_EQ(c2.prepare_seconds, 0);
  EXPECT_TRUE(identical(a1, c2));  // the cached bed is the bed

  // Every particle centre inside the bin and at or below the trim height, up to the elastic
  // rebound of the unloaded top layer after trimming: the overlaps under the removed
  // overburden, a few m g / kn = 1.4e-2 N / 1963 N/m = 7 um per layer; 0.05 d = 0.5 mm covers
  // the whole bed depth.
  for (const auto& p : a1.positions) {
    EXPECT_LE(p.z, b.bed_depth_m + 0.05 * b.soil.particle_diameter_m);
    EXPECT_LE(std::abs(p.x), b.bin_width_m / 2);
  }
  // A poured monodisperse bed: solid fraction between loose random (0.55) and dense random
  // (0.64) packing, less the wall-layer deficit of a bin only 8 particles wide (~10%).
  EXPECT_GT(a1.solid_fraction, 0.45);
  EXPECT_LT(a1.solid_fraction, 0.645);
}

// Two preparations of one bed at once (a sweep's first runs on two workers) build it once: the
// second, started while the first is still pouring, waits for the first's lock and then reads
// its file; a waiter that is cancelled gives up instead of waiting.
TEST(Bed, ConcurrentPreparationsOfOneBedBuildItOnce) {
  const Bed b = small_bed(11);
  const auto dir = testing::cache_dir("bed_lock_test");
  std::filesystem::remove(dir / ("bed-" + bed_hash(b) + ".bin"));
  std::optional<std::thread> second;
  BedState waited_for;
  bool cancelled_waiter_gave_up = false;
  auto on_first_progress = [&](double) {
    if (second) return;
    // The first holds the lock now and has not written the file yet.
    try {
      prepare_bed(b, dir, [] { return true; });
    } catch (const Cancelled&) {
      cancelled_waiter_gave_up = true;
    }
    second.emplace([&] { waited_for = prepare_bed(b, dir); });
  };
  const BedState first = prepare_bed(b, dir, {}, on_first_progress);
  ASSERT_TRUE(second.has_value());
  second->join();
  EXPECT_TRUE(cancelled_waiter_gave_up);
  EXPECT_FALSE(first.from_cache);
  EXPECT_TRUE(waited_for.from_cache);  // read the first's file, did not pour its own
  EXPECT_TRUE(identical(first, waited_for));
}

TEST(Bed, HashDependsOnInputs) {
  const Bed b = small_bed(7);
  EXPECT_NE(bed_hash(b), bed_hash(small_bed(8)));
  Bed c = b;
  c.soil.model.ball_ball.friction = 0.3;
  EXPECT_NE(bed_hash(b), bed_hash(c));
  Bed d = b;
  d.soil.model.bond.tensile_strength_pa = 1;  // bonds are installed at load: same packing
  EXPECT_EQ(bed_hash(b), bed_hash(d));
  // A packing settled at another modulus (the vane calibration's shared bed) is the bed settled
  // with that modulus, whatever modulus the run then uses.
  Bed stiff = b;
  stiff.soil.model.ball_ball.effective_modulus_pa = 1e8;
  Bed shared = b;
  shared.settle_modulus_pa = 1e8;
  EXPECT_NE(bed_hash(b), bed_hash(shared));
  EXPECT_EQ(bed_hash(stiff), bed_hash(shared));
  shared.soil.model.ball_ball.effective_modulus_pa = 3e5;
  EXPECT_EQ(bed_hash(stiff), bed_hash(shared));
  // A bed poured with its own model (Bed::pour_model) is that model's bed: the run's contact
  // model, walls included, no longer enters the hash, and an unchanged pour model is the
  // soil's own bed.
  Bed poured = b;
  poured.pour_model = b.soil.model;
  EXPECT_EQ(bed_hash(b), bed_hash(poured));
  poured.soil.model.ball_wall.friction = 0;
  poured.soil.model.ball_ball.shear_damping_ratio = 1;
  EXPECT_EQ(bed_hash(b), bed_hash(poured));
  poured.pour_model->ball_ball.friction = 0;
  EXPECT_NE(bed_hash(b), bed_hash(poured));
  Bed frictionless = b;
  frictionless.soil.model.ball_ball.friction = 0;
  EXPECT_EQ(bed_hash(frictionless), bed_hash(poured));
}

TEST(Bed, BadBinNamesTheField) {
  Bed b = small_bed(1);
  b.bed_depth_m = 0.5;
  try {
    prepare_bed(b, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bed_depth_m"), std::string::npos);
  }
  b = small_bed(1);
  b.settle_modulus_pa = -1;
  try {
    prepare_bed(b, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("settle_modulus_pa"), std::string::npos);
  }
}

}  // namespace
}  // namespace furrow::scenarios
