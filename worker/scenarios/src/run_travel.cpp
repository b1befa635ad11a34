// Travelling tools (disc, blade, hoe, user mesh): the tool enters the bin through its start
// wall at y = 0, moves along +y at constant speed until its engaged front is one particle
// diameter from the far wall, and the forces are averaged over the steady window defined by
// the tool's position (docs/scenarios.md, "Steady window").
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "furrow/scenarios/bed.h"
#include "furrow/scenarios/measure.h"
#include "furrow/scenarios/pictures.h"
#include "furrow/scenarios/placement.h"
#include "furrow/scenarios/run_common.h"
#include "furrow/scenarios/sections.h"
#include "furrow/scenarios/stats.h"
#include "furrow/scenarios/tools.h"

namespace furrow::scenarios {
namespace {

using dem::Vec3;
constexpr int kFlushEvery = 50;         // history samples per sink call
constexpr int kHeightEvery = 5;         // history samples between throw-height scans
constexpr double kHeightWindowM = 0.1;  // throw-height box: this far ahead of the tool front
constexpr double kSurchargeDepths = 3;  // surface-rise profile: this many tool depths ahead
constexpr int kStatBlocks = 10;

struct ToolSetup {
  Placement place;
  std::unique_ptr<dem::Wall> wall;
  std::vector<dem::Triangle> outline;  // body frame, for the running section's picture only
  double station_spacing_m = 0.05;
  std::string name;
};

// The tool's wall and picture outline over its placement (placement.h): the placement and its
// checks are the set-up's, shared with the run spec's validation at submit.
ToolSetup setup_tool(const ScenarioSpec& spec, std::ostringstream& notes) {
  PlacedTool placed = place_tool(spec);
  ToolSetup t;
  t.place = placed.place;
  const Tool& tool = spec.tool;
  switch (tool.kind) {
    case ToolKind::kDisc: {
      const DiscTool& d = tool.disc;
      // the body's z = 0 face is the cutting face; with the bevel on the cutting side it is the
      // smaller one (the placement's lowest point, at the full radius, is then the back rim)
      const double r0 = d.bevel_on_cutting_side ? d.back_radius_m : d.face_radius_m;
      const double r1 = d.bevel_on_cutting_side ? d.face_radius_m : d.back_radius_m;
      if (d.facets > 0) {
        if (!d.faces) throw std::invalid_argument("tool.disc: facets needs the faces");
        t.wall = dem::make_mesh(disc_outline_triangles(r0, r1, d.thickness_m, d.facets));
        notes << "disc: faceted, " << d.facets << " facets around (tool.disc.facets)\n";
      } else {
        t.wall = d.faces ? dem::make_disc(r0, r1, d.thickness_m)
                         : dem::make_cone_band(r0, r1, d.thickness_m);
      }
      if (!d.faces) notes << "disc: the bevel band alone, open faces (tool.disc.faces false)\n";
      if (d.bevel_on_cutting_side)
        notes << "disc: the bevel on the cutting side (tool.disc.bevel_on_cutting_side)\n";
      t.outline = disc_outline_triangles(r0, r1, d.thickness_m);
      t.station_spacing_m = 0.05;  // the study: sections every 50 mm
      t.name = "disc";
      notes << "disc: flat cutting face normal n = (cos g cos t, sin g cos t, -sin t), throw side "
               "+x, furrow line x = "
            << -tool.disc.lateral_offset_m << " m (off the bin centre line)\n";
      return t;
    }
    case ToolKind::kBlade:
      t.station_spacing_m = 0.025;
      t.name = "blade";
      notes << "blade: sharp prism (horizontal bottom from the tip, zero clearance), rake "
            << tool.blade.rake_deg << " deg, width " << tool.blade.width_m << " m, thickness "
            << tool.blade.thickness_m << " m\n";
      break;
    case ToolKind::kHoe:
      for (const auto& a : placed.assumptions) notes << "hoe: " << a << "\n";
      t.station_spacing_m = 0.025;  // the study: slices every 25 mm
      t.name = "hoe";
      break;
    case ToolKind::kMesh:
      t.station_spacing_m = 0.025;
      t.name = "mesh";
      break;
    case ToolKind::kVane:
      break;  // place_tool refused it
  }
  t.outline = placed.triangles;
  t.wall = dem::make_mesh(std::move(placed.triangles));
  return t;
}

// The slab |x - x_m| <= half_m as it is now, displacements since `before`, with the tool's
// outline where its mid-plane cuts the tool's triangles (moved to where the wall is now).
ParticleSection running_section(const dem::Simulation& sim, std::size_t wall,
                                const std::vector<dem::Triangle>& outline, const Snapshot& before,
                                const ScenarioSpec& spec, double x_m, double half_m) {
  const Snapshot now = snapshot(sim);
  ParticleSection s =
      particle_section(now, disturbed(before, now, spec.disturbed_threshold_m), 0, x_m, half_m);
  s.time_s = sim.time();
  std::vector<dem::Triangle> world;
  world.reserve(outline.size());
  for (const dem::Triangle& t : outline)
    world.push_back({sim.wall_point_to_world(wall, t.a), sim.wall_point_to_world(wall, t.b),
                     sim.wall_point_to_world(wall, t.c)});
  add_tool_outline(s, world);
  return s;
}

}  // namespace

ScenarioResult run_travel(const ScenarioSpec& spec, ProgressSink& sink, const RunOptions& options) {
  ScenarioResult res;
  std::ostringstream notes;
  begin_result(spec, res, notes);
  if (!(spec.point.speed_m_s > 0 && spec.point.speed_m_s <= 20))
    throw std::invalid_argument("point.speed_m_s must be in (0, 20] m/s");
  if (!(spec.history_every >= 1)) throw std::invalid_argument("history_every must be >= 1");

  const Bed& bed = spec.bed;
  const double zs = bed.bed_depth_m, dp = bed.soil.particle_diameter_m, L = bed.bin_length_m;
  const double half_w = bed.bin_width_m / 2;
  // The tool is placed and its travel planned (and both checked) before the bed is made.
  ToolSetup tool = setup_tool(spec, notes);
  Placement& pl = tool.place;
  const TravelPlan plan = plan_travel(bed, pl);
  const double y_start = plan.y_start_m, y_end = plan.y_end_m;
  const double w0 = plan.window_start_m, w1 = plan.window_end_m;
  res.metrics.push_back({"window_start_y_m", w0});
  res.metrics.push_back({"window_end_y_m", w1});

  const BedState st = prepare_bed_for(spec, sink, options, res);
  dem::Simulation sim(run_params(spec));
  load_bed(sim, bed, st, spec.effects.strength_depth_gradient_per_m);
  res.bonds_installed = static_cast<std::int64_t>(sim.bonds().installed);
  res.particles = static_cast<std::int64_t>(sim.size());

  dem::LinearContactParams mat = tool_material(spec);
  dem::WallMotion motion;
  motion.velocity = {0, spec.point.speed_m_s, 0};
  motion.spin_axis = pl.spin_axis;
  if (spec.tool.kind == ToolKind::kDisc) {
    const DiscTool& d = spec.tool.disc;
    motion.spin_rate =
        d.imposed_spin_rad_s != 0 ? d.imposed_spin_rad_s : spec.point.speed_m_s / d.face_radius_m;
    motion.free_spin = d.free_rolling || spec.effects.free_rolling_disc;
    motion.moment_of_inertia = d.inertia_kg_m2;
    motion.bearing_torque = std::max(d.bearing_torque_nm, spec.effects.bearing_torque_nm);
    notes << "disc spin: "
          << (motion.free_spin ? "free rolling on a bearing, initial " : "imposed ")
          << motion.spin_rate << " rad/s about -n (lowest point moves backwards)";
    if (motion.free_spin)
      notes << ", bearing torque " << motion.bearing_torque << " N m, inertia "
            << motion.moment_of_inertia << " kg m2";
    notes << "\n";
  }
  const std::size_t wall = sim.add_wall(std::move(tool.wall), pl.pose, motion, mat);
  const Vec3 origin0 = sim.wall_origin(wall);

  const Snapshot before = snapshot(sim);
  ThrowHeightTracker height(before, zs, spec.disturbed_threshold_m);
  // Bins of one diameter over three tool depths: past the failure wedge's surface length
  // d (cot alpha + cot beta), 1.2 - 2 d for a vertical blade.
  const int surcharge_bins =
      std::max(4, static_cast<int>(std::ceil(kSurchargeDepths * spec.point.depth_m / dp)));
  std::vector<double> surcharge_sum(static_cast<std::size_t>(surcharge_bins), 0.0);
  int surcharge_scans = 0;
  std::vector<HistorySample> pending;
  std::vector<double> draft, vert, lat, torque;
  const auto t0 = std::chrono::steady_clock::now();
  const double travel_total = y_end - y_start;
  int sample_count = 0;
  // The running section (the study's figure 34): the slab along the tool path, taken once when
  // the reference point first passes the steady window's middle.
  const double section_half = std::max(0.01, dp) / 2;
  const double y_section = (w0 + w1) / 2;
  bool section_taken = false;
  // The disc's load by part over the steady window (cutting face, back face, bevel band): which
  // part of the tool carries which force. A touching ball is on the cutting face's side when its
  // centre lies before the face's plane, on the back face when behind it within the back face's
  // radius, on the band otherwise (the band's normal leans back by 34 deg: its balls sit beyond
  // the back radius).
  const bool split_disc = spec.tool.kind == ToolKind::kDisc;
  // 0 cutting face, 1 back face, 2 band; 3: the band's balls ahead of the disc's axis (along
  // travel), where the rolling rim comes down into the soil (the rest: where it rises out of it)
  std::array<Vec3, 4> part_load{};
  int part_samples = 0;
  while (true) {
    const double y_ref = y_start + (sim.wall_origin(wall).y - origin0.y);
    if (y_ref >= y_end) break;
    sim.step(static_cast<std::size_t>(spec.history_every));
    if (sink.cancelled()) throw Cancelled{};
    const dem::WallLoad load = sim.wall_load(wall, sim.wall_origin(wall));
    HistorySample h;
    h.step = static_cast<std::int64_t>(sim.stats().steps);
    h.time_s = sim.time();
    h.travel_m = sim.wall_origin(wall).y - origin0.y;
    h.draft_n = -load.force.y;
    h.vertical_n = load.force.z;
    h.lateral_n = -load.force.x;
    h.torque_nm = load.axial_torque;
    h.spin_rad_s = load.spin_rate;
    pending.push_back(h);
    const double y_now = y_start + h.travel_m;
    if (y_now >= w0 && y_now <= w1) {
      if (draft.empty()) res.window_first_step = h.step;
      res.window_last_step = h.step;
      draft.push_back(h.draft_n);
      vert.push_back(h.vertical_n);
      lat.push_back(h.lateral_n);
      torque.push_back(h.torque_nm);
      if (split_disc) {
        const Vec3 o = sim.wall_origin(wall), axis = pl.spin_axis;  // axis: face -> back
        for (const auto& pf : sim.wall_particle_forces(wall)) {
          const Vec3 d = sim.position(pf.particle) - o;
          const double z = dot(d, axis), rho = norm(d - axis * z);
          // the face the bevel turns away from by the side alone, the other by the radius
          const DiscTool& dt = spec.tool.disc;
          const int part = dt.bevel_on_cutting_side
                               ? (z > dt.thickness_m ? 1 : rho <= dt.back_radius_m ? 0 : 2)
                               : (z < 0 ? 0 : rho <= dt.back_radius_m ? 1 : 2);
          part_load[static_cast<std::size_t>(part)] += pf.force;
          if (part == 2 && d.y > 0) part_load[3] += pf.force;  // travel is +y
        }
        ++part_samples;
      }
      if (sample_count % kHeightEvery == 0) {
        height.update(sim, y_now - dp, y_now + pl.ahead_m + kHeightWindowM, pl.x_lo_m - 2 * dp,
                      pl.x_hi_m + 2 * dp);
        const std::vector<double> rise = surface_rise_ahead(
            before, snapshot(sim), pl.x_lo_m, pl.x_hi_m, y_now + pl.ahead_m, dp, surcharge_bins);
        for (std::size_t k = 0; k < rise.size(); ++k) surcharge_sum[k] += rise[k];
        ++surcharge_scans;
      }
    }
    if (!section_taken && y_now >= y_section) {
      section_taken = true;
      res.running_section =
          running_section(sim, wall, tool.outline, before, spec, pl.furrow_point.x, section_half);
      res.running_section.tool_y_m = y_now;
      res.running_section.tool_tip_z_m = zs - spec.point.depth_m;
    }
    ++sample_count;
    if (static_cast<int>(pending.size()) >= kFlushEvery) {
      sink.samples(pending);
      pending.clear();
      sink.progress(0.1 + 0.85 * std::clamp(h.travel_m / travel_total, 0.0, 1.0));
    }
  }
  if (!pending.empty()) sink.samples(pending);
  res.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.steps = static_cast<std::int64_t>(sim.stats().steps);
  res.timestep_s = sim.timestep();
  if (split_disc && part_samples > 0) {
    static const char* kPart[4] = {"face", "back", "band", "band_ahead"};
    for (std::size_t k = 0; k < 4; ++k) {
      const Vec3 f = part_load[k] / static_cast<double>(part_samples);
      const std::string q = std::string("disc_") + kPart[k];
      res.metrics.push_back({q + "_draft_n", -f.y});
      res.metrics.push_back({q + "_vertical_n", f.z});
      res.metrics.push_back({q + "_lateral_n", -f.x});
    }
  }
  // The engine's bookkeeping, for the cost of a run (docs/models.md, "Neighbour search").
  res.metrics.push_back({"neighbour_rebuilds", static_cast<double>(sim.stats().neighbour_rebuilds)});
  res.metrics.push_back({"wall_refreshes", static_cast<double>(sim.stats().wall_refreshes)});
  if (spec.sleeping_soil && res.steps > 0 && sim.size() > 0)  // the integration work saved
    res.metrics.push_back({"asleep_ball_step_fraction",
                           static_cast<double>(sim.stats().asleep_ball_steps) /
                               (static_cast<double>(res.steps) * static_cast<double>(sim.size()))});
  res.draft_n = block_stat(draft, kStatBlocks);
  res.vertical_n = block_stat(vert, kStatBlocks);
  res.lateral_n = block_stat(lat, kStatBlocks);
  res.torque_nm = block_stat(torque, kStatBlocks);
  const dem::BondCounts bc = sim.bonds();
  res.bonds_broken_tension = static_cast<std::int64_t>(bc.broken_tension);
  res.bonds_broken_shear = static_cast<std::int64_t>(bc.broken_shear);
  res.throw_height_m = height.max_height();
  // The surcharge profile: the wedge's q = gamma h (tests/scenarios/blade_test.cpp).
  for (std::size_t k = 0; k < surcharge_sum.size() && surcharge_scans > 0; ++k)
    res.metrics.push_back(
        {"surcharge_rise_m_" + std::to_string(k), surcharge_sum[k] / surcharge_scans});

  // Disturbance measurements at stations the whole tool has passed.
  const Snapshot after = snapshot(sim);
  const std::vector<bool> moved = disturbed(before, after, spec.disturbed_threshold_m);
  const double y_passed = y_end - pl.behind_m - dp;
  ThrowSettings ts;
  ts.furrow_x_m = pl.furrow_point.x;
  ts.slice_thickness_m = std::max(0.01, dp);
  ts.particle_diameter_m = dp;
  for (double y = L / 3; y <= std::min(2 * L / 3, y_passed) + 1e-9; y += tool.station_spacing_m)
    ts.stations_y_m.push_back(y);
  if (ts.stations_y_m.empty() && y_passed > dp)
    ts.stations_y_m.push_back(std::min(L / 3, y_passed));
  if (!ts.stations_y_m.empty()) {
    const ThrowResult tr = lateral_throw(after, moved, ts, EdgeRule{});
    res.throw_left_m = tr.left_m_mean;
    res.throw_right_m = tr.right_m_mean;
    res.throw_total_m = tr.total_m_mean;
    res.throw_station_y_m = tr.station_y_m;
    res.throw_station_left_m = tr.left_m;
    res.throw_station_right_m = tr.right_m;
    // Sensitivity of the throw to the bulk-edge rule.
    for (const EdgeRule& r : {EdgeRule{2, 2.5, 0}, EdgeRule{4, 2.5, 0}, EdgeRule{3, 2.0, 0},
                              EdgeRule{3, 3.0, 0}, EdgeRule{3, 2.5, 95}, EdgeRule{3, 2.5, 98}}) {
      const ThrowResult s = lateral_throw(after, moved, ts, r);
      res.metrics.push_back({"throw_total_m_" + r.label(), s.total_m_mean});
      res.metrics.push_back({"throw_right_m_" + r.label(), s.right_m_mean});
    }
    const double ylo = ts.stations_y_m.front() - ts.slice_thickness_m / 2;
    const double yhi = ts.stations_y_m.back() + ts.slice_thickness_m / 2;
    res.disturbed_area_m2 = disturbed_area(before, moved, ylo, yhi, st.solid_fraction);
    const Profile prof =
        surface_change(before, after, -half_w, half_w, ylo, std::max(yhi, ylo + dp), dp);
    res.profile_x_m = prof.x_m;
    res.profile_z_m = prof.dz_m;
    const SurfaceProfiles abs_prof =
        surface_profiles(before, after, -half_w, half_w, ylo, std::max(yhi, ylo + dp), dp);
    res.profile_before_z_m = abs_prof.before_z_m;
    res.profile_after_z_m = abs_prof.after_z_m;
    res.profile_y_lo_m = ylo;
    res.profile_y_hi_m = std::max(yhi, ylo + dp);
    // The study's figure 32: the slab across the furrow, mid-way along the throw stations.
    res.after_section = particle_section(after, moved, 1, (ylo + yhi) / 2, section_half);
    res.after_section.time_s = sim.time();
    res.after_section.tool_y_m = y_end;
    res.after_section.tool_tip_z_m = zs - spec.point.depth_m;
  }
  add_pictures(spec, before, after, moved, sim.time(), res);
  res.tool_path_x_m = pl.furrow_point.x;
  res.travel_start_y_m = y_start;
  res.travel_end_y_m = y_end;
  std::size_t n_moved = 0;
  for (bool m : moved) n_moved += m ? 1 : 0;
  res.metrics.push_back({"disturbed_particles", static_cast<double>(n_moved)});
  res.metrics.push_back({"furrow_x_m", pl.furrow_point.x});
  notes << "steady window: reference (lowest tool point) y in [" << w0 << ", " << w1
        << "] m; throw stations: " << ts.stations_y_m.size() << " every " << tool.station_spacing_m
        << " m, slices " << ts.slice_thickness_m << " m thick; edge rule " << EdgeRule{}.label()
        << "\n";
  res.notes += notes.str();
  sink.progress(1.0);
  return res;
}

}  // namespace furrow::scenarios
