#include "summary_pictures.h"

namespace furrow::worker {
namespace {

void copy_section(const scenarios::ParticleSection& in, v1::ParticleSection* out) {
  out->set_plane_axis(in.plane_axis);
  out->set_plane_m(in.plane_m);
  out->set_half_thickness_m(in.half_thickness_m);
  out->set_time_s(in.time_s);
  out->set_tool_y_m(in.tool_y_m);
  out->set_tool_tip_z_m(in.tool_tip_z_m);
  out->mutable_u_m()->Add(in.u_m.begin(), in.u_m.end());
  out->mutable_z_m()->Add(in.z_m.begin(), in.z_m.end());
  out->mutable_r_m()->Add(in.r_m.begin(), in.r_m.end());
  out->set_disturbed(std::string(in.disturbed.begin(), in.disturbed.end()));
  out->mutable_tool_segments_m()->Add(in.tool_segments_m.begin(), in.tool_segments_m.end());
}

}  // namespace

void add_pictures(const scenarios::ScenarioResult& r, v1::RunSummary& s) {
  s.set_disturbed_threshold_m(r.disturbed_threshold_m);
  if (r.top_view.nx == 0) return;  // no travelling tool (vane): no top view
  const scenarios::TopView& t = r.top_view;
  v1::TopView* v = s.mutable_top_view();
  v->set_x0_m(t.x0_m);
  v->set_y0_m(t.y0_m);
  v->set_cell_m(t.cell_m);
  v->set_nx(t.nx);
  v->set_ny(t.ny);
  v->set_top_disturbed(std::string(t.top_disturbed.begin(), t.top_disturbed.end()));
  v->mutable_disturbed_fraction()->Add(t.disturbed_fraction.begin(), t.disturbed_fraction.end());
  v->mutable_surface_rise_m()->Add(t.surface_rise_m.begin(), t.surface_rise_m.end());
  s.mutable_furrow_profile_before_z_m()->Add(r.profile_before_z_m.begin(),
                                             r.profile_before_z_m.end());
  s.mutable_furrow_profile_after_z_m()->Add(r.profile_after_z_m.begin(), r.profile_after_z_m.end());
  s.set_profile_y_lo_m(r.profile_y_lo_m);
  s.set_profile_y_hi_m(r.profile_y_hi_m);
  s.set_surface_z_m(r.surface_z_m);
  s.set_tool_path_x_m(r.tool_path_x_m);
  s.set_travel_start_y_m(r.travel_start_y_m);
  s.set_travel_end_y_m(r.travel_end_y_m);
  if (!r.running_section.empty()) copy_section(r.running_section, s.mutable_running_section());
  if (!r.after_section.empty()) copy_section(r.after_section, s.mutable_after_section());
}

}  // namespace furrow::worker
