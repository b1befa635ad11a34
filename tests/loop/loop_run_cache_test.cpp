// The local loop driver's run cache (furrow_loop_run --run-cache): what it stores comes back
// exactly, a line cut short by a crash is ignored, and every field of a run's identity changes
// its key.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "furrow/loop/run_cache.h"

namespace furrow::loop {
namespace {

SimRequest request() {
  SimRequest r;
  r.point = {"disc", "sandy_loam", 10, 0, 0.0375, 2.22};
  r.seed = 3;
  r.fidelity = "test";
  return r;
}

TEST(RunCache, StoredRunsComeBackExactlyAndACutLineIsIgnored) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "furrow_run_cache_test.tsv").string();
  std::filesystem::remove(path);
  Outputs a;
  a[Output::kDraft] = 26.527971699529203;
  a[Output::kVertical] = 1.0 / 3.0;
  {
    RunCache c(path);
    c.add("key a", a);
  }
  std::ofstream(path, std::ios::app) << "key b\t draft_n=1";  // a crash mid-line: no newline
  RunCache c(path);
  ASSERT_EQ(c.size(), 1u);
  ASSERT_NE(c.find("key a"), nullptr);
  EXPECT_EQ(*(*c.find("key a"))[Output::kDraft], *a[Output::kDraft]);  // bit for bit
  EXPECT_EQ(*(*c.find("key a"))[Output::kVertical], *a[Output::kVertical]);
  EXPECT_FALSE((*c.find("key a"))[Output::kLateral].has_value());
  EXPECT_EQ(c.find("key b"), nullptr);
  std::filesystem::remove(path);
}

TEST(RunCache, EveryFieldOfARunChangesItsKey) {
  std::vector<SimRequest> variants(14, request());
  variants[1].seed = 4;
  variants[2].fidelity = "mini";
  variants[3].point.tool = "hoe/triple_shoot";
  variants[4].point.soil = "clay";
  variants[5].point.gang_deg = 10.000000000000002;  // the next double: keys are exact
  variants[6].point.tilt_deg = 10;
  variants[7].point.depth_m = 0.05;
  variants[8].point.speed_m_s = 3;
  variants[9].effects.rolling_resistance = 0.1;
  variants[10].effects.tool_friction_factor = 0.8;
  variants[11].effects.bond_radius_factor = 0.7;
  variants[12].effects.free_rolling_disc = true;
  variants[13].effects.strength_depth_gradient_per_m = 4;
  std::set<std::string> keys;
  for (const auto& v : variants) keys.insert(run_key(v));
  EXPECT_EQ(keys.size(), variants.size());
  // The request's purpose, id and row do not make a different simulation.
  SimRequest same = request();
  same.id = 99;
  same.purpose = Purpose::kFinal;
  same.row = 5;
  EXPECT_EQ(run_key(same), run_key(request()));
}

}  // namespace
}  // namespace furrow::loop
