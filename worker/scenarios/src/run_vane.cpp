// Vane shear test (geometry.md): four vanes 16.5 x 50 x 2 mm as two crossed blocks centred on
// the can axis, inserted at insertion_speed until their tops are flush with the surface, then
// rotated at rotation_rpm through rotation_deg. Torque = -sum of the axial torques of the soil
// on the vanes about the axis (PHYSICS.md section 8: exact sum of r x F), so a resisting
// torque is positive. Beside it, the study's own reading ("the total contact force [on a vane]
// ... a concentrated force acting in the normal direction at the center of the vane", times
// that centre's distance from the axis, summed over the vanes): a sum of force magnitudes, so it
// also counts the vertical and radial load on the blades (the insertion's residue), which the
// axial r x F does not.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "furrow/scenarios/pictures.h"
#include "furrow/scenarios/run_common.h"
#include "furrow/scenarios/stats.h"

namespace furrow::scenarios {
namespace {
constexpr int kFlushEvery = 50;
constexpr double kResidualFraction = 0.2;  // residual torque: mean over the last 20% of rotation

// The study's torque reading at one instant: per blade, the resultant of the soil's contact
// forces on it taken as acting at the blade's centre (half the blade width from the axis), as
// its magnitude (the study's words) and as its component along the blade's normal. Each block
// wall is two blades, one each side of the axis; a particle's force goes to the blade on its side.
struct StudyReading {
  double magnitude_nm = 0, normal_nm = 0;
};
StudyReading study_reading(const dem::Simulation& sim, const std::vector<std::size_t>& walls,
                           double blade_width_m, double angle_rad) {
  StudyReading r;
  const double arm = blade_width_m / 2;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const double a = angle_rad + static_cast<double>(k) * std::numbers::pi / 2;
    const dem::Vec3 along{std::cos(a), std::sin(a), 0}, normal{-std::sin(a), std::cos(a), 0};
    dem::Vec3 side[2];
    for (const auto& pf : sim.wall_particle_forces(walls[k])) {
      const dem::Vec3 x = sim.position(pf.particle) - sim.wall_origin(walls[k]);
      side[dem::dot(x, along) >= 0 ? 0 : 1] += pf.force;
    }
    for (const dem::Vec3& f : side) {
      r.magnitude_nm += dem::norm(f) * arm;
      r.normal_nm += std::abs(dem::dot(f, normal)) * arm;
    }
  }
  return r;
}

// The vane's sizes and speeds, checked before the bed is made.
void check_vane(const ScenarioSpec& spec) {
  const VaneTool& v = spec.tool.vane;
  if (v.blades != 4 && v.blades != 2)
    throw std::invalid_argument(
        "tool.vane.blades must be 2 or 4 (crossed blocks through the axis)");
  if (!(v.blade_width_m > 0 && v.blade_height_m > 0 && v.blade_thickness_m > 0))
    throw std::invalid_argument("tool.vane: blade sizes must be > 0 m");
  if (!(v.insertion_speed_m_s > 0 && v.insertion_speed_m_s <= 10))
    throw std::invalid_argument("tool.vane.insertion_speed_m_s must be in (0, 10] m/s");
  if (!(v.rotation_rpm > 0 && v.rotation_rpm <= 600))
    throw std::invalid_argument("tool.vane.rotation_rpm must be in (0, 600] rpm");
  if (!(v.rotation_deg > 0 && v.rotation_deg <= 360))
    throw std::invalid_argument("tool.vane.rotation_deg must be in (0, 360] deg");
  if (!spec.bed.cylinder) throw std::invalid_argument("bed.cylinder must be true for the vane");
  if (v.blade_width_m >= spec.bed.bin_width_m / 2)
    throw std::invalid_argument("tool.vane.blade_width_m must be < the can radius");
  if (!(v.insertion_modulus_pa >= 0 && v.insertion_modulus_pa <= 1e10))
    throw std::invalid_argument(
        "tool.vane.insertion_modulus_pa must be 0 (the soil's) or in (0, 1e10] Pa");
}

// The blades as crossed blocks through the axis, their bottoms one particle diameter above the
// highest particle top, moving down at the insertion speed. Returns the walls.
std::vector<std::size_t> add_vanes(dem::Simulation& sim, const ScenarioSpec& spec, double z_start) {
  const VaneTool& v = spec.tool.vane;
  const dem::Vec3 half{v.blade_width_m, v.blade_thickness_m / 2, v.blade_height_m / 2};
  const dem::LinearContactParams mat = tool_material(spec);
  std::vector<std::size_t> walls;
  dem::WallMotion insert;
  insert.velocity = {0, 0, -v.insertion_speed_m_s};
  for (int k = 0; k < v.blades / 2; ++k) {
    const double a = k * std::numbers::pi / 2;
    dem::WallPose pose;
    pose.origin = {0, 0, z_start};
    pose.axis_x = {std::cos(a), std::sin(a), 0};
    pose.axis_y = {-std::sin(a), std::cos(a), 0};
    walls.push_back(sim.add_wall(dem::make_block(half), pose, insert, mat));
  }
  return walls;
}

// The study's order (VaneTool::insertion_modulus_pa): after the insertion, the particles' modulus
// assigned to every contact, ball-ball and ball-wall (the vanes' and the can's; PFC's contact
// method deformability over all contacts). The linear force is absolute (k times the overlap),
// so the overlaps the soft insertion left push with the assigned stiffness from the next step on.
void assign_soil_modulus(dem::Simulation& sim, const ScenarioSpec& spec) {
  const double modulus = spec.bed.soil.model.ball_ball.effective_modulus_pa;
  dem::ModelParams p = run_params(spec);
  p.ball_wall.effective_modulus_pa = modulus;
  sim.set_params(p);
  for (std::size_t w = 0; w < sim.wall_count(); ++w) {
    dem::LinearContactParams m = sim.wall_material(w);
    m.effective_modulus_pa = modulus;
    sim.set_wall_material(w, m);
  }
}

// The history: one sample of the vanes' summed load after each batch of steps, flushed to the
// sink every kFlushEvery samples with the run's progress.
class VaneHistory {
 public:
  VaneHistory(const dem::Simulation& sim, const std::vector<std::size_t>& walls, ProgressSink& sink)
      : sim_(sim), walls_(walls), sink_(sink) {}
  HistorySample sample(double progress_fraction, double angle) {
    dem::WallLoad load;
    for (std::size_t w : walls_) {
      const dem::WallLoad l = sim_.wall_load(w, sim_.wall_origin(w));
      load.force += l.force;
      load.axial_torque += l.axial_torque;
      load.spin_rate = l.spin_rate;
      load.contacts += l.contacts;
    }
    HistorySample h;
    h.step = static_cast<std::int64_t>(sim_.stats().steps);
    h.time_s = sim_.time();
    h.travel_m = angle;  // vane: rotation angle in rad (insertion: 0)
    h.vertical_n = load.force.z;
    h.torque_nm = -load.axial_torque;
    h.spin_rad_s = load.spin_rate;
    pending_.push_back(h);
    if (static_cast<int>(pending_.size()) >= kFlushEvery) {
      sink_.samples(pending_);
      pending_.clear();
      sink_.progress(0.1 + 0.85 * progress_fraction);
    }
    return h;
  }
  void flush() {
    if (!pending_.empty()) sink_.samples(pending_);
  }

 private:
  const dem::Simulation& sim_;
  const std::vector<std::size_t>& walls_;
  ProgressSink& sink_;
  std::vector<HistorySample> pending_;
};

// Down at the insertion speed from z_start until the vane tops are flush with the surface
// (z_flush: the blocks' centre height then), without overshooting by more than one step.
void insert_vanes(dem::Simulation& sim, const ScenarioSpec& spec,
                  const std::vector<std::size_t>& walls, double z_start, double z_flush,
                  VaneHistory& history, ProgressSink& sink) {
  const VaneTool& v = spec.tool.vane;
  const double insert_len = z_start - z_flush;
  while (sim.wall_origin(walls[0]).z > z_flush) {
    const double remaining = sim.wall_origin(walls[0]).z - z_flush;
    const auto n = static_cast<std::size_t>(spec.history_every);
    // Do not overshoot by more than one step: finish with single steps.
    sim.step(remaining > v.insertion_speed_m_s * sim.timestep() * static_cast<double>(n) ? n : 1);
    if (sink.cancelled()) throw Cancelled{};
    history.sample(0.3 * (1 - remaining / insert_len), 0);
  }
}

// The rotation's torque history and the study's reading at its peak.
struct Rotation {
  std::vector<double> torque, angle;
  StudyReading study_peak;
};

// About +z through the axis (each block's origin is on the axis) at rotation_rpm through
// rotation_deg; the torque samples form the result's window.
Rotation rotate_vanes(dem::Simulation& sim, const ScenarioSpec& spec,
                      const std::vector<std::size_t>& walls, VaneHistory& history,
                      ProgressSink& sink, ScenarioResult& res) {
  const VaneTool& v = spec.tool.vane;
  const double omega = v.rotation_rpm * 2 * std::numbers::pi / 60;
  const double angle_total = v.rotation_deg * std::numbers::pi / 180;
  dem::WallMotion rot;
  rot.spin_axis = {0, 0, 1};
  rot.spin_rate = omega;
  for (std::size_t w : walls) sim.set_wall_motion(w, rot);
  const double t_rot0 = sim.time();
  Rotation r;
  while (omega * (sim.time() - t_rot0) < angle_total) {
    sim.step(static_cast<std::size_t>(spec.history_every));
    if (sink.cancelled()) throw Cancelled{};
    const double a = omega * (sim.time() - t_rot0);
    const HistorySample h = history.sample(0.3 + 0.7 * a / angle_total, a);
    if (r.torque.empty()) res.window_first_step = h.step;
    res.window_last_step = h.step;
    r.torque.push_back(h.torque_nm);
    r.angle.push_back(a);
    const StudyReading sr = study_reading(sim, walls, v.blade_width_m, a);
    r.study_peak.magnitude_nm = std::max(r.study_peak.magnitude_nm, sr.magnitude_nm);
    r.study_peak.normal_nm = std::max(r.study_peak.normal_nm, sr.normal_nm);
  }
  return r;
}

// Peak and residual torque, the torque's statistics, the shear strength, the study's readings and
// the run's notes.
void write_vane_result(const ScenarioSpec& spec, const dem::Simulation& sim, const Rotation& r,
                       const StudyReading& at_insertion_end, std::ostringstream& notes,
                       ScenarioResult& res) {
  const VaneTool& v = spec.tool.vane;
  res.steps = static_cast<std::int64_t>(sim.stats().steps);
  res.timestep_s = sim.timestep();
  if (!r.torque.empty()) {
    res.peak_torque_nm = *std::max_element(r.torque.begin(), r.torque.end());
    const auto first =
        static_cast<std::size_t>(static_cast<double>(r.torque.size()) * (1 - kResidualFraction));
    double s = 0;
    for (std::size_t i = first; i < r.torque.size(); ++i) s += r.torque[i];
    res.residual_torque_nm = s / static_cast<double>(r.torque.size() - first);
    res.torque_nm = block_stat(r.torque, 10);
  }
  const dem::BondCounts bc = sim.bonds();
  res.bonds_broken_tension = static_cast<std::int64_t>(bc.broken_tension);
  res.bonds_broken_shear = static_cast<std::int64_t>(bc.broken_shear);
  // Shear strength from the torque for a cylinder of diameter D, height H, side plus the bottom
  // end (top flush): T = pi D^2 (H/2 + D/12) tau (PHYSICS.md section 8).
  const double D = 2 * v.blade_width_m, H = v.blade_height_m;
  const double k = std::numbers::pi * D * D * (H / 2 + D / 12);
  if (res.peak_torque_nm)
    res.metrics.push_back({"peak_shear_strength_pa", *res.peak_torque_nm / k});
  res.metrics.push_back({"study_reading_peak_nm", r.study_peak.magnitude_nm});
  res.metrics.push_back({"study_reading_normal_peak_nm", r.study_peak.normal_nm});
  res.metrics.push_back({"study_reading_insertion_end_nm", at_insertion_end.magnitude_nm});
  notes << "vane: " << v.blades << " blades as " << v.blades / 2 << " crossed blocks "
        << 2 * v.blade_width_m << " x " << v.blade_thickness_m << " x " << v.blade_height_m
        << " m; insertion " << v.insertion_speed_m_s << " m/s to flush; rotation " << v.rotation_rpm
        << " rpm through " << v.rotation_deg
        << " deg; torque = -sum axial torque about +z; residual = mean of the last "
        << kResidualFraction * 100 << "% of the rotation; torque Stat over the whole rotation; "
        << "study_reading_*: per blade |resultant| (or its normal part) x half the blade width, "
        << "summed over the blades (the study's reading), peak over the rotation and at the end "
           "of the insertion\n";
  if (v.insertion_modulus_pa > 0)
    notes << "vane in the study's order: the packing settled and the vane inserted with ball-ball E* "
          << v.insertion_modulus_pa << " Pa, then E* " << spec.bed.soil.model.ball_ball.effective_modulus_pa
          << " Pa assigned to every contact (walls too) before the rotation\n";
  res.notes += notes.str();
}

}  // namespace

ScenarioResult run_vane(const ScenarioSpec& spec, ProgressSink& sink, const RunOptions& options) {
  ScenarioResult res;
  std::ostringstream notes;
  begin_result(spec, res, notes);
  check_vane(spec);
  const VaneTool& v = spec.tool.vane;
  const BedState st = prepare_bed_for(spec, sink, options, res);
  const double zs = st.surface_z_m, dp = spec.bed.soil.particle_diameter_m;
  if (v.blade_height_m >= zs)
    throw std::invalid_argument("tool.vane.blade_height_m must be < bed depth");
  // With an insertion modulus, the ball-ball contacts are soft until the insertion ends (the
  // walls keep their own law until then).
  dem::ModelParams inserting = run_params(spec);
  if (v.insertion_modulus_pa > 0) inserting.ball_ball.effective_modulus_pa = v.insertion_modulus_pa;
  dem::Simulation sim(inserting);
  load_bed(sim, spec.bed, st, spec.effects.strength_depth_gradient_per_m);
  const Snapshot before = snapshot(sim);  // for the optional VTK snapshot at the end
  res.bonds_installed = static_cast<std::int64_t>(sim.bonds().installed);
  res.particles = static_cast<std::int64_t>(sim.size());

  // Start with the vane bottoms one particle diameter above the highest particle top.
  double top = 0;
  for (std::size_t i = 0; i < sim.size(); ++i)
    top = std::max(top, sim.position(i).z + sim.radius(i));
  const double z_start = top + dp + v.blade_height_m / 2;
  const double z_flush = zs - v.blade_height_m / 2;  // tops flush with the original surface
  const std::vector<std::size_t> walls = add_vanes(sim, spec, z_start);
  VaneHistory history(sim, walls, sink);
  const auto t0 = std::chrono::steady_clock::now();
  insert_vanes(sim, spec, walls, z_start, z_flush, history, sink);
  const StudyReading at_insertion_end = study_reading(sim, walls, v.blade_width_m, 0);
  if (v.insertion_modulus_pa > 0) assign_soil_modulus(sim, spec);
  const Rotation rotation = rotate_vanes(sim, spec, walls, history, sink, res);
  history.flush();
  res.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_vane_result(spec, sim, rotation, at_insertion_end, notes, res);
  if (spec.snapshot) {
    const Snapshot after = snapshot(sim);
    res.snapshot_vtp = snapshot_vtp(
        before, after, disturbed(before, after, spec.disturbed_threshold_m), sim.time());
  }
  res.disturbed_threshold_m = spec.disturbed_threshold_m;
  sink.progress(1.0);
  return res;
}

}  // namespace furrow::scenarios
