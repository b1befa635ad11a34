#include "runner.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "furrow/dem/io/particles.h"
#include "furrow/dem/simulation.h"

namespace furrow::dem::scene {
namespace {

io::ParticleData snapshot(const Simulation& sim, const std::vector<Vec3>& initial) {
  io::ParticleData d;
  const std::size_t n = sim.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t id = sim.id(i);
    d.position.push_back(sim.position(i));
    d.radius.push_back(sim.radius(i));
    d.velocity.push_back(sim.velocity(i));
    d.spin.push_back(sim.spin(i));
    d.id.push_back(static_cast<std::int64_t>(id));
    d.displacement.push_back(sim.position(i) - initial.at(id));
  }
  return d;
}

std::string step_name(std::size_t step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "particles_%09zu.vtp", step);
  return buf;
}

}  // namespace

RunResult run_scene(Scene& scene, std::ostream& log) {
  Simulation sim(scene.params);
  for (const ParticleSpec& p : scene.particles) {
    const std::size_t i = sim.add_particle(p.position, p.radius, p.density, p.velocity);
    if (!(p.spin == Vec3{})) sim.set_spin(i, p.spin);
  }
  std::vector<Vec3> initial(sim.size());
  for (std::size_t i = 0; i < sim.size(); ++i) initial.at(sim.id(i)) = sim.position(i);
  std::vector<std::size_t> wall_ids;
  for (WallSpec& w : scene.walls)
    wall_ids.push_back(sim.add_wall(std::move(w.geometry), w.pose, w.motion, w.material));

  std::filesystem::create_directories(scene.output_dir);
  const std::filesystem::path dir(scene.output_dir);
  std::vector<std::ofstream> history;
  if (scene.wall_history_every > 0)
    for (const WallSpec& w : scene.walls) {
      history.emplace_back(dir / ("wall_" + w.name + ".csv"));
      if (!history.back())
        throw std::runtime_error("cannot write " + (dir / ("wall_" + w.name + ".csv")).string());
      history.back().precision(12);
      history.back() << "step,time_s,fx_n,fy_n,fz_n,mx_nm,my_nm,mz_nm,axial_torque_nm,"
                        "spin_rad_s,contacts\n";
    }
  std::vector<std::pair<double, std::string>> frames;
  RunResult r;
  auto write_vtk = [&](std::size_t step) {
    const std::string file = step_name(step);
    io::write_vtp((dir / file).string(), snapshot(sim, initial), sim.time(),
                  scene.vtk_binary ? io::VtpEncoding::kBinary : io::VtpEncoding::kAscii);
    frames.emplace_back(sim.time(), file);
    io::write_pvd((dir / "particles.pvd").string(), frames);  // rewritten: valid if stopped
    ++r.snapshots;
  };
  auto write_history = [&](std::size_t step) {
    for (std::size_t k = 0; k < wall_ids.size(); ++k) {
      const WallSpec& w = scene.walls[k];
      const Vec3 ref = w.fixed_reference ? w.reference : sim.wall_origin(wall_ids[k]);
      const WallLoad l = sim.wall_load(wall_ids[k], ref);
      history[k] << step << "," << sim.time() << "," << l.force.x << "," << l.force.y << ","
                 << l.force.z << "," << l.moment.x << "," << l.moment.y << "," << l.moment.z << ","
                 << l.axial_torque << "," << l.spin_rate << "," << l.contacts << "\n";
    }
    ++r.history_rows;
  };

  log << "scene " << scene.name << ": " << sim.size() << " particles, " << sim.wall_count()
      << " walls\n"
      << describe(scene.params) << "\n";
  if (scene.install_bonds && scene.bond_step == 0)
    log << "bonds installed at step 0: " << sim.install_bonds(scene.bond_max_gap_m) << "\n";
  if (scene.vtk_every > 0) write_vtk(0);

  const bool by_time = scene.time_s > 0;
  std::size_t step = 0;
  auto done = [&] {
    // A small relative margin so that rounding of the accumulated time does not add a step.
    return by_time ? sim.time() >= scene.time_s * (1 - 1e-12) : step >= scene.steps;
  };
  while (!done()) {
    // Step in chunks up to the next event (output, bonds, end); one step at a time when the run
    // length is a time, so that it stops at the first step reaching it.
    std::size_t next = by_time ? step + 1 : scene.steps;
    for (std::size_t every : {scene.wall_history_every, scene.vtk_every})
      if (every > 0) next = std::min(next, (step / every + 1) * every);
    if (scene.install_bonds && scene.bond_step > step) next = std::min(next, scene.bond_step);
    sim.step(next - step);
    step = next;
    if (scene.install_bonds && scene.bond_step == step)
      log << "bonds installed at step " << step << ": " << sim.install_bonds(scene.bond_max_gap_m)
          << "\n";
    if (scene.wall_history_every > 0 && step % scene.wall_history_every == 0) write_history(step);
    if (scene.vtk_every > 0 && step % scene.vtk_every == 0) write_vtk(step);
  }
  r.steps = step;
  r.time_s = sim.time();
  r.timestep_s = sim.timestep();
  const StepStats& st = sim.stats();
  log << "done: " << step << " steps, t = " << sim.time() << " s, dt = " << sim.timestep()
      << " s (critical " << st.critical_timestep << " s), " << st.contacts << " contacts, "
      << st.wall_contacts << " wall contacts, " << st.neighbour_rebuilds
      << " neighbour rebuilds; output in " << scene.output_dir << "\n";
  return r;
}

}  // namespace furrow::dem::scene
