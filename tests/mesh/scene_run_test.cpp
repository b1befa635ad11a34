// The example scene sphere_drop_plane.yaml run through the scene runner: the first wall contact
// comes at the free-fall time, and the wall history and VTK snapshots are written as promised.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "furrow/dem/io/particles.h"
#include "runner.h"
#include "scene.h"

namespace furrow::dem::scene {
namespace {

std::string source_dir() {
  const char* s = std::getenv("FURROW_SOURCE_DIR");
  return s ? s : ".";
}

TEST(SceneRun, SphereDropOnPlaneFirstContactAtFreeFallTime) {
  Scene s = load_scene(source_dir() + "/worker/dem/tools/scenes/sphere_drop_plane.yaml");
  const auto out = std::filesystem::temp_directory_path() / "furrow_scene_run_drop";
  std::filesystem::remove_all(out);
  s.output_dir = out.string();
  const double h = s.particles.at(0).position.z, r = s.particles.at(0).radius;
  const double g = -s.params.gravity.z;
  std::ostringstream log;
  const RunResult res = run_scene(s, log);
  const double dt = res.timestep_s;
  EXPECT_GE(res.time_s, 0.3);
  EXPECT_LT(res.time_s, 0.3 + dt * (1 + 1e-9));  // stops at the first step reaching 0.3 s

  // Wall history: first sampled row with a contact. The sphere touches at
  // t* = sqrt(2 (h - R) / g); the leapfrog's free-fall position is off by O(g t dt), shifting
  // the touch by about one step, and rows are written every 10 steps: t* - 2 dt <= t <= t* + 12 dt.
  std::ifstream csv(out / "wall_floor.csv");
  ASSERT_TRUE(csv);
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "step,time_s,fx_n,fy_n,fz_n,mx_nm,my_nm,mz_nm,axial_torque_nm,spin_rad_s,contacts");
  std::size_t rows = 0;
  double t_first = -1, fz = 0, fx = 1;
  while (std::getline(csv, line)) {
    ++rows;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 11u);
    if (t_first < 0 && v[10] > 0) {
      t_first = v[1];
      fx = v[2];
      fz = v[4];
    }
  }
  EXPECT_EQ(rows, res.history_rows);
  EXPECT_EQ(rows, res.steps / 10);
  const double t_star = std::sqrt(2 * (h - r) / g);
  EXPECT_GE(t_first, t_star - 2 * dt);
  EXPECT_LE(t_first, t_star + 12 * dt);
  EXPECT_LT(fz, 0.0);  // the sphere pushes the floor down
  EXPECT_EQ(fx, 0.0);  // head-on: no tangential force at all

  // Snapshots at steps 0, 2000, 4000, ... and a collection listing them.
  EXPECT_EQ(res.snapshots, res.steps / 2000 + 1);
  const std::string pvd = io::read_text_file((out / "particles.pvd").string());
  EXPECT_NE(pvd.find("particles_000000000.vtp"), std::string::npos);
  EXPECT_NE(pvd.find("particles_000002000.vtp"), std::string::npos);
  const std::string vtp = io::read_text_file((out / "particles_000002000.vtp").string());
  EXPECT_NE(vtp.find("NumberOfPoints=\"1\""), std::string::npos);
  EXPECT_NE(vtp.find("<AppendedData encoding=\"raw\">"), std::string::npos);  // default binary
  EXPECT_NE(vtp.find("Name=\"displacement\""), std::string::npos);
}

}  // namespace
}  // namespace furrow::dem::scene
