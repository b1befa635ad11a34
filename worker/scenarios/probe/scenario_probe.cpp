// One scenario run from key-value arguments, printing one RESULT line (and, for the blade, the
// planar wedge at the literature phi range): the direct-runner numbers in
// docs/reproduction/direct/ were made with it (keys: docs/reproduction/direct/README.md). Not
// part of the service.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "furrow/scenarios/analytic.h"
#include "furrow/scenarios/base.h"
#include "furrow/scenarios/hoe.h"
#include "furrow/scenarios/metrics.h"
#include "furrow/scenarios/presets.h"
#include "furrow/scenarios/scenario.h"
#include "furrow/scenarios/tools.h"
using namespace furrow::scenarios;
namespace {

struct Sink : ProgressSink {
  std::vector<HistorySample> h;
  void progress(double) override {}
  void samples(std::span<const HistorySample> s) override { h.insert(h.end(), s.begin(), s.end()); }
  bool cancelled() override { return false; }
};

// The probe's arguments: `key value` pairs, read as numbers (g) or text (gs) with defaults.
struct Args {
  std::map<std::string, std::string> a;
  bool count(const char* k) const { return a.count(k) != 0; }
  double g(const char* k, double def) const { return count(k) ? std::atof(a.at(k).c_str()) : def; }
  std::string gs(const char* k, std::string def) const { return count(k) ? a.at(k) : def; }
};

ToolKind tool_kind(const std::string& tool) {
  return tool == "vane"   ? ToolKind::kVane
         : tool == "hoe"  ? ToolKind::kHoe
         : tool == "disc" ? ToolKind::kDisc
                          : ToolKind::kBlade;
}

// The probe's soil preset (key `soil`). Its default is the disc's soil for every tool, not
// default_soil_preset (base.h): the probe's recorded commands (docs/reproduction/direct/README.md)
// keep their meaning.
std::string probe_soil(const Args& a) { return a.gs("soil", "sandy_loam"); }

// On the preset soil base_scenario made: the classic keys (E, mu, beta, alpha), the study's
// unstated inputs (the screen) and the bed's size.
void apply_soil_keys(const Args& a, ToolKind k, ScenarioSpec& s) {
  auto g = [&](const char* key, double def) { return a.g(key, def); };
  const std::string soil = probe_soil(a);
  const bool a_clay = soil.rfind("clay", 0) == 0;  // the clay presets are bonded for every tool
  if (a.count("E") && soil == "clay") {
    s.bed.soil = clay(s.bed.soil.particle_diameter_m, g("E", 5.692e7));
  } else if (a.count("E")) {
    s.bed.soil.model.ball_ball.effective_modulus_pa = g("E", 0);
    s.bed.soil.model.ball_wall.effective_modulus_pa = g("E", 0);
  }
  // the disc runs in the study's bonded sandy loam; the blade's checks are unbonded
  if (!g("bond", 0) && !a_clay && !g("keepbond", k == ToolKind::kDisc))
    s.bed.soil.model.bond = furrow::dem::ParallelBondParams{};
  if (a.count("mu")) {
    s.bed.soil.model.ball_ball.friction = g("mu", 0.5);
    s.bed.soil.model.ball_wall.friction = g("muw", g("mu", 0.5));
  }
  if (a.count("beta")) {
    s.bed.soil.model.ball_ball.normal_damping_ratio = g("beta", 1.0);
    s.bed.soil.model.ball_wall.normal_damping_ratio = g("betaw", g("beta", 1.0));
  }
  if (a.count("alpha")) s.bed.soil.model.local_damping = g("alpha", 0.5);
  // The study's unstated inputs, one key each (the screen of docs/reproduction/direct/README.md).
  // A key that changes the contact model keeps the packing: the bed is poured with the model
  // before these keys (Bed::pour_model) and relaxed under the changed one.
  furrow::dem::ModelParams& m = s.bed.soil.model;
  const furrow::dem::ModelParams poured = m;
  bool screened = false;
  auto set = [&](const char* key, auto apply) {
    if (!a.count(key)) return;
    apply(g(key, 0));
    screened = true;
  };
  set("dpmode", [&](double v) { m.ball_ball.dashpot_mode = m.ball_wall.dashpot_mode = (int)v; });
  set("betabb", [&](double v) { m.ball_ball.normal_damping_ratio = v; });
  set("betaw_only", [&](double v) { m.ball_wall.normal_damping_ratio = v; });
  set("sratio",
      [&](double v) { m.ball_ball.shear_damping_ratio = m.ball_wall.shear_damping_ratio = v; });
  set("kratio", [&](double v) { m.ball_ball.stiffness_ratio = m.ball_wall.stiffness_ratio = v; });
  set("bkratio", [&](double v) { m.bond.stiffness_ratio = v; });
  set("brmul", [&](double v) { m.bond.radius_multiplier = v; });
  set("bmcf", [&](double v) { m.bond.moment_factor = v; });
  set("bdash", [&](double v) { m.bond.dashpots_while_apart = v != 0; });
  set("Eb", [&](double v) { m.bond.effective_modulus_pa = v; });  // the bonds' E-bar* (Pa)
  set("muw_only", [&](double v) { m.ball_wall.friction = v; });
  set("mubb", [&](double v) { m.ball_ball.friction = v; });
  set("Ew", [&](double v) { m.ball_wall.effective_modulus_pa = v; });
  set("alpharun", [&](double v) { m.local_damping = v; });
  set("relax", [](double) {});  // the baseline through the same pour-and-relax path
  if (screened) s.bed.pour_model = poured;
  if (a.count("pourmu")) {  // pour and settle with this friction (ball-ball and ball-wall)
    furrow::dem::ModelParams p = poured;
    p.ball_ball.friction = p.ball_wall.friction = g("pourmu", 0.5);
    s.bed.pour_model = p;
  }
  if (a.count("rho")) s.bed.soil.particle_density_kg_m3 = g("rho", 2650);
  if (a.count("bondx")) {  // the bonds' strength (tensile and cohesion) times bondx
    s.bed.soil.model.bond.tensile_strength_pa *= g("bondx", 1);
    s.bed.soil.model.bond.cohesion_pa *= g("bondx", 1);
  }
  if (a.count("binw")) s.bed.bin_width_m = g("binw", 0);
  if (a.count("binl")) s.bed.bin_length_m = g("binl", 0);
  if (a.count("bedd")) s.bed.bed_depth_m = g("bedd", 0);
  if (a.count("binh")) s.bed.bin_height_m = g("binh", 0);
}

// The scenario the keys describe (keys: docs/reproduction/direct/README.md).
ScenarioSpec build_scenario(const Args& a) {
  auto g = [&](const char* key, double def) { return a.g(key, def); };
  auto gs = [&](const char* key, std::string def) { return a.gs(key, def); };
  ScenarioBase base;  // the fidelity's bed and the preset soil, as the service and the loop
  base.fidelity = gs("fid", "test");
  base.tool.kind = tool_kind(gs("tool", "blade"));
  if (base.tool.kind == ToolKind::kHoe)
    base.tool.hoe = hoe_preset(gs("preset", "single_shoot_spread"));
  base.particle_diameter_m = g("dp", 0);
  base.soil_preset = probe_soil(a);
  base.seed = (std::uint64_t)g("seed", 1);
  ScenarioSpec s = base_scenario(base);
  const ToolKind k = s.tool.kind;
  apply_soil_keys(a, k, s);
  if (a.count("settleE")) s.bed.settle_modulus_pa = g("settleE", 0);
  s.bed.relax_after_assign = g("norelax", 0) == 0;  // norelax 1: the tool starts at once
  s.bed.soil.model.gravity.z = -9.81 * g("G", 1.0);
  s.point.gang_angle_deg = g("gang", 10);
  s.point.tilt_angle_deg = g("tilt", 0);
  s.tool.disc.imposed_spin_rad_s = g("spin", 0);
  s.tool.disc.faces = g("faces", 1) != 0;  // faces 0: the bevel band alone (an uncapped cone)
  s.tool.disc.facets = (int)g("facets", 0);  // N > 0: a triangle mesh, N facets around
  s.tool.disc.bevel_on_cutting_side = g("bevelcut", 0) != 0;  // the bevel on the cutting side
  s.tool.disc.tilt_pivot = parse_tilt_pivot(gs("pivot", "centre"));  // or lowest_point
  s.tool.blade.width_m = g("w", 0.06);
  s.tool.blade.rake_deg = g("rake", 90);
  s.point.depth_m = g("d", 0.025);
  s.point.speed_m_s = g("v", 1.0);
  s.tool.vane.insertion_speed_m_s = g("vins", 0.25);
  s.tool.vane.rotation_rpm = g("rpm", 60);
  s.tool.vane.rotation_deg = g("rot", 30);
  s.tool.vane.insertion_modulus_pa = g("vinsE", 0);  // > 0: inserted soft, the moduli after
  s.timestep_safety = g("safety", 0.8);
  s.undamped_tool_run = g("undamped", 0) != 0;
  s.sleeping_soil = g("sleep", 0) != 0;
  // The loop's candidates (Effects), on the bed as poured: what the loop's runs do.
  s.effects.bond_radius_factor = g("brfac", 1);
  s.effects.tool_friction_factor = g("mufac", 1);
  if (a.count("sleepv")) s.bed.soil.model.sleep.speed_m_s = g("sleepv", 0);  // 0 = derived
  if (a.count("sleept")) s.bed.soil.model.sleep.quiet_time_s = g("sleept", 0);
  if (a.count("sleepf")) s.bed.soil.model.sleep.force_fraction = g("sleepf", 0.01);
  if (a.count("sleepw")) s.bed.soil.model.sleep.wake_force_fraction = g("sleepw", 0);  // 0 = derived
  if (a.count("sleepwake")) s.bed.soil.model.sleep.wake_on_force = g("sleepwake", 1) != 0;
  s.history_every = (int)g("every", 10);
  return s;
}

// histfile: every history sample; HIST: the tool's draft (vane: torque) in eight travel bins.
void print_history(const Args& a, ToolKind k, const std::vector<HistorySample>& h) {
  if (a.count("histfile")) {  // every history sample: step, time, travel (vane: angle, rad)
    if (std::FILE* f = std::fopen(a.a.at("histfile").c_str(), "w")) {
      std::fprintf(f, "step,time_s,travel,draft_n,vertical_n,torque_nm\n");
      for (const auto& x : h)
        std::fprintf(f, "%lld,%.6g,%.6g,%.6g,%.6g,%.6g\n", (long long)x.step, x.time_s, x.travel_m,
                     x.draft_n, x.vertical_n, x.torque_nm);
      std::fclose(f);
    }
  }
  if (!h.empty()) {
    int nb = 8;
    double tmax = h.back().travel_m;
    std::printf("HIST");
    for (int b = 0; b < nb; ++b) {
      double sd = 0, st = 0;
      int n = 0;
      for (auto& x : h) {
        double f = x.travel_m / tmax;
        if (f >= b / (double)nb && f < (b + 1) / (double)nb) {
          sd += (k == ToolKind::kVane ? x.torque_nm : x.draft_n);
          st += x.travel_m;
          ++n;
        }
      }
      std::printf(" [%.3f: %.4f]", n ? st / n : 0, n ? sd / n : 0);
    }
    std::printf("\n");
  }
}

// THROW and STATS, and the disc's load by part (PARTS) or the vane's readings (VANE).
void print_run_lines(const ScenarioSpec& s, ToolKind k, const ScenarioResult& r,
                     const std::vector<HistorySample>& h) {
  std::printf(
      "THROW total %.4f height %.4f left %.4f right %.4f lat %.3f bonds %lld broken %lld/%lld\n",
      r.throw_total_m.value_or(-1), r.throw_height_m.value_or(-1), r.throw_left_m.value_or(-1),
      r.throw_right_m.value_or(-1), r.lateral_n.mean, (long long)r.bonds_installed,
      (long long)r.bonds_broken_tension, (long long)r.bonds_broken_shear);
  const double asleep = find_metric(r, "asleep_ball_step_fraction").value_or(0),
               rebuilds = find_metric(r, "neighbour_rebuilds").value_or(0),
               refreshes = find_metric(r, "wall_refreshes").value_or(0);
  std::printf(
      "STATS gang %g tilt %g vert_se %.3f lat_se %.3f spin %.3f asleep %.3f rebuilds %.0f "
      "wall_refreshes %.0f\n",
      s.point.gang_angle_deg, s.point.tilt_angle_deg, r.vertical_n.standard_error,
      r.lateral_n.standard_error, h.empty() ? 0.0 : h.back().spin_rad_s, asleep,
      rebuilds, refreshes);
  if (k == ToolKind::kDisc) {  // the load by part of the disc (run_travel.cpp)
    std::printf("PARTS");
    for (auto& m : r.metrics)
      if (m.name.rfind("disc_", 0) == 0) std::printf(" %s %.3f", m.name.c_str() + 5, m.value);
    std::printf("\n");
  }
  if (k == ToolKind::kVane) {  // the study's reading beside furrow's r x F torque (run_vane.cpp)
    std::printf("VANE");
    for (auto& m : r.metrics)
      if (m.name.rfind("study_reading_", 0) == 0) std::printf(" %s %.5f", m.name.c_str(), m.value);
    std::printf("\n");
  }
}

// The blade against the planar wedge at the literature's phi range, with and without the
// surcharge of the run's measured surface rise (SURFACE_RISE_MM, WEDGE, WEDGE_WITH_HEAP).
void print_blade_wedges(const Args& a, const ScenarioSpec& s, const ScenarioResult& r, double sf) {
  auto g = [&](const char* key, double def) { return a.g(key, def); };
  const double dp = s.bed.soil.particle_diameter_m;
  const double gz = 9.81 * g("G", 1.0);
  const double deg = 180 / 3.141592653589793,
               mu_w = std::atan(s.bed.soil.model.ball_wall.friction) * deg;
  std::vector<double> rise;  // the run's surface-rise profile ahead of the blade
  for (std::size_t k = 0;; ++k) {
    const std::string name = "surcharge_rise_m_" + std::to_string(k);
    const auto it = std::find_if(r.metrics.begin(), r.metrics.end(),
                                 [&name](const auto& m) { return m.name == name; });
    if (it == r.metrics.end()) break;
    rise.push_back(it->value);
  }
  std::printf("SURFACE_RISE_MM");
  for (double h : rise) std::printf(" %.1f", 1000 * h);
  std::printf("\n");
  std::vector<WedgeForces> heaped;
  std::printf("WEDGE");
  for (const auto& [phi, del] :
       {std::pair{21.0, mu_w / 2}, std::pair{28.0, mu_w}, std::pair{35.0, mu_w}}) {
    WedgeSoil ws;
    ws.unit_weight_n_m3 = s.bed.soil.particle_density_kg_m3 * sf * gz;
    ws.gravity_m_s2 = gz;
    ws.friction_angle_deg = phi;
    ws.tool_friction_angle_deg = del;
    WedgeTool wt;
    wt.rake_deg = s.tool.blade.rake_deg;
    wt.depth_m = s.point.depth_m;
    wt.width_m = s.tool.blade.width_m;
    wt.speed_m_s = s.point.speed_m_s;
    wt.narrow_tine = true;
    const WedgeForces wf = wedge_forces(ws, wt);
    std::printf(" phi%g_delta%.1f %.3f %.3f", phi, del, wf.draft_n, wf.vertical_n);
    heaped.push_back(wedge_forces_with_heap(ws, wt, rise, dp));
  }
  std::printf("\nWEDGE_WITH_HEAP");  // the same three, under the measured surcharge
  for (const WedgeForces& wf : heaped)
    std::printf(" %.3f %.3f (q %.1f Pa, beta %.1f)", wf.draft_n, wf.vertical_n, wf.surcharge_pa,
                wf.factors.beta_deg);
  std::printf("\n");
}

// RESULT: the one line the direct-runner tables were made from.
void print_result(const Args& a, const ScenarioSpec& s, const ScenarioResult& r, double sf) {
  auto g = [&](const char* key, double def) { return a.g(key, def); };
  const std::string tool = a.gs("tool", "blade");
  const double dp = s.bed.soil.particle_diameter_m;
  std::printf(
      "RESULT tool=%s dp=%g d=%g v=%g rake=%g mu=%g beta=%g alpha=%g | draft %.3f se %.3f vert "
      "%.3f | torque %.5f se %.5f peak %.5f residual %.5f | sf %.4f n %lld steps %lld dt %.3g bed "
      "%.1fs run %.1fs bed_hash %s\n",
      tool.c_str(), dp, s.point.depth_m, s.point.speed_m_s, s.tool.blade.rake_deg, g("mu", 0.5),
      g("beta", 1), g("alpha", 0.5), r.draft_n.mean, r.draft_n.standard_error, r.vertical_n.mean,
      r.torque_nm.mean, r.torque_nm.standard_error, r.peak_torque_nm.value_or(0),
      r.residual_torque_nm.value_or(0), sf, (long long)r.particles, (long long)r.steps,
      r.timestep_s, r.bed_seconds, r.run_seconds, r.bed_hash.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) a.a[argv[i]] = argv[i + 1];
  const ScenarioSpec s = build_scenario(a);
  const ToolKind k = s.tool.kind;
  Sink sink;
  RunOptions o;
  o.bed_cache_dir = a.gs("cache", "/tmp/sp/beds");
  o.threads = (int)a.g("threads", 1);
  ScenarioResult r = run(s, sink, o);
  print_history(a, k, sink.h);
  const double sf = find_metric(r, "bed_solid_fraction").value_or(0);
  print_run_lines(s, k, r, sink.h);
  if (k == ToolKind::kBlade) print_blade_wedges(a, s, r, sf);
  print_result(a, s, r, sf);
}
