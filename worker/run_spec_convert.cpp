#include "run_spec_convert.h"

#include <stdexcept>

#include "furrow/dem/version.h"
#include "summary_pictures.h"

namespace furrow::worker {
namespace {
void copy_stat(const scenarios::Stat& in, v1::Stat* out) {
  out->set_mean(in.mean);
  out->set_sd(in.sd);
  out->set_standard_error(in.standard_error);
  out->set_blocks(in.blocks);
}
}  // namespace

v1::RunSummary to_summary(const scenarios::ScenarioResult& r, const scenarios::ScenarioSpec& spec,
                          std::uint64_t seed) {
  v1::RunSummary s;
  copy_stat(r.draft_n, s.mutable_draft_n());
  copy_stat(r.vertical_n, s.mutable_vertical_n());
  copy_stat(r.lateral_n, s.mutable_lateral_n());
  copy_stat(r.torque_nm, s.mutable_torque_nm());
  s.set_window_first_step(r.window_first_step);
  s.set_window_last_step(r.window_last_step);
  if (r.throw_left_m) s.set_throw_left_m(*r.throw_left_m);
  if (r.throw_right_m) s.set_throw_right_m(*r.throw_right_m);
  if (r.throw_total_m) s.set_throw_total_m(*r.throw_total_m);
  if (r.throw_height_m) s.set_throw_height_m(*r.throw_height_m);
  if (r.disturbed_area_m2) s.set_disturbed_area_m2(*r.disturbed_area_m2);
  if (r.peak_torque_nm) s.set_peak_torque_nm(*r.peak_torque_nm);
  if (r.residual_torque_nm) s.set_residual_torque_nm(*r.residual_torque_nm);
  for (double x : r.profile_x_m) s.add_furrow_profile_x_m(x);
  for (double z : r.profile_z_m) s.add_furrow_profile_z_m(z);
  s.set_particles(r.particles);
  s.set_steps(r.steps);
  s.set_timestep_s(r.timestep_s);
  s.set_bonds_installed(r.bonds_installed);
  s.set_bonds_broken_tension(r.bonds_broken_tension);
  s.set_bonds_broken_shear(r.bonds_broken_shear);
  s.set_bed_seconds(r.bed_seconds);
  s.set_run_seconds(r.run_seconds);
  s.set_model_version(std::string(dem::model_version()));
  s.set_fidelity(spec.fidelity);
  s.set_seed(seed);
  s.set_bed_hash(r.bed_hash);
  s.set_notes(r.notes);
  for (const scenarios::NamedValue& m : r.metrics) {
    v1::Metric* out = s.add_metrics();
    out->set_name(m.name);
    out->set_value(m.value);
  }
  add_pictures(r, s);
  return s;
}

}  // namespace furrow::worker
