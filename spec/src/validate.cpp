#include "furrow/spec/validate.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/unknown_field_set.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cctype>
#include <cstring>
#include <functional>
#include <set>
#include <sstream>
#include <tuple>
#include <vector>

#include "furrow/dem/mesh_io.h"
#include "furrow/scenarios/effects.h"
#include "furrow/scenarios/tool_kinds.h"
#include "furrow/scenarios/placement.h"
#include "furrow/scenarios/presets.h"
#include "furrow/scenarios/ranges.h"
#include "furrow/spec/text.h"
#include "furrow/spec/expand.h"
#include "furrow/spec/run_to_scenario.h"
#include "furrow/spec/spec_version.h"

namespace furrow::spec {
namespace {

using furrow::v1::Fidelity;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw InvalidSpec(field, field + ": " + what);
}

const char* const kHoePresets[] = {"single_shoot_spread", "double_shoot_side_band",
                                   "double_shoot_paired_row", "triple_shoot"};

// A value echoed in an error: at most 40 bytes, anything outside printable ASCII as \xNN, so an
// error never carries a megabyte or a terminal escape back to the caller.
std::string quoted(const std::string& v) {
  std::string out = "'";
  for (std::size_t i = 0; i < v.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(v[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out + (v.size() > 40 ? "'... (" + std::to_string(v.size()) + " bytes)" : "'");
}

// A name people read (a study, a dataset, a mesh): at most max_bytes of valid UTF-8 with no
// control characters (C0, DEL, C1) and no bidirectional overrides or isolates, which would let
// a name rewrite what `furrow list` prints around it. `multiline` allows tab and newline.
void check_text(const std::string& field, const std::string& v, std::size_t max_bytes,
                bool multiline = false) {
  if (v.size() > max_bytes) {
    fail(field, "is " + std::to_string(v.size()) + " bytes long; allowed up to " +
                    std::to_string(max_bytes));
  }
  for (std::size_t i = 0; i < v.size();) {
    const text::CodePoint c = text::decode_utf8(v, i);
    if (c.length == 0) fail(field, "is not valid UTF-8 at byte " + std::to_string(i));
    const std::uint32_t cp = c.value;
    const bool allowed_space = multiline && (cp == '\t' || cp == '\n');
    const bool control = text::is_control(cp) && !allowed_space;
    const bool bidi = text::is_bidi_control(cp);
    if (control || bidi) {
      char hex[16];
      std::snprintf(hex, sizeof hex, "U+%04X", static_cast<unsigned>(cp));
      fail(field, std::string("holds the ") +
                      (bidi ? "bidirectional control " : "control character ") + hex + " at byte " +
                      std::to_string(i) + "; names are plain text");
    }
    i += static_cast<std::size_t>(c.length);
  }
}

void finite(const std::string& field, double v) {
  if (!std::isfinite(v)) fail(field, "must be a finite number, got " + num(v));
}

// lo <= v <= hi. With zero_default, 0 means "use the preset or default" and is always allowed.
void range(const std::string& field, double v, double lo, double hi, const char* unit,
           bool zero_default = false) {
  finite(field, v);
  if (zero_default && v == 0) return;
  if (v < lo || v > hi) {
    fail(field, "= " + num(v) + " is out of range; allowed " + num(lo) + " .. " + num(hi) + " " +
                    unit + (zero_default ? " (or 0 for the default)" : ""));
  }
}

// The same against a range the scenarios own (furrow/scenarios/ranges.h): what the worker accepts.
void range(const std::string& field, double v, const furrow::scenarios::ranges::Range& r,
           const char* unit, bool zero_default = false) {
  range(field, v, r.lo, r.hi, unit, zero_default);
}

// Soil parameters are `optional`: absent keeps the preset's value, present is range-checked
// as given (an explicit 0 is a real value, e.g. frictionless).
void check_soil_preset(const std::string& field, const std::string& preset) {
  if (preset.empty()) return;
  const std::vector<std::string> names = furrow::scenarios::soil_preset_names();
  if (std::find(names.begin(), names.end(), preset) != names.end()) return;
  fail(field, "unknown preset " + quoted(preset) + "; allowed: " +
                  furrow::scenarios::soil_preset_names_text());
}

void check_soil(const furrow::v1::Soil& s, const std::string& p) {
  check_soil_preset(p + ".preset", s.preset());
#define FURROW_SOIL(name, lo, hi, unit) \
  if (s.has_##name()) range(p + "." #name, s.name(), lo, hi, unit)
  FURROW_SOIL(particle_diameter_m, 0.001, 0.05, "m");
  FURROW_SOIL(particle_density_kg_m3, 500, 5000, "kg/m3");
  FURROW_SOIL(effective_modulus_pa, 1e3, 1e10, "Pa");
  FURROW_SOIL(stiffness_ratio, 0.5, 10, "");
  FURROW_SOIL(friction, 0, 2, "");
  FURROW_SOIL(bond_effective_modulus_pa, 0, 1e11, "Pa");
  FURROW_SOIL(bond_stiffness_ratio, 0.5, 10, "");
  FURROW_SOIL(bond_radius_multiplier, 0.1, 2, "");
  FURROW_SOIL(bond_tensile_strength_pa, 0, 1e9, "Pa");
  FURROW_SOIL(bond_cohesion_pa, 0, 1e9, "Pa");
  FURROW_SOIL(bond_friction_angle_deg, 0, 89, "deg");
  FURROW_SOIL(bond_moment_factor, 0, 1, "");
  FURROW_SOIL(normal_damping_ratio, 0, 2, "");
  FURROW_SOIL(shear_damping_ratio, 0, 2, "");
  FURROW_SOIL(local_damping, 0, 0.99, "");
  FURROW_SOIL(wall_effective_modulus_pa, 1e3, 1e10, "Pa");
  FURROW_SOIL(wall_friction, 0, 2, "");
  FURROW_SOIL(bed_depth_m, 0.01, 1, "m");
  FURROW_SOIL(bin_length_m, 0.1, 10, "m");
  FURROW_SOIL(bin_width_m, 0.05, 5, "m");
  FURROW_SOIL(bin_height_m, 0.05, 2, "m");
  FURROW_SOIL(pour_friction, 0, 2, "");
#undef FURROW_SOIL
}

void check_tool(const furrow::v1::Tool& t, const std::string& p) {
  switch (t.kind_case()) {
    case furrow::v1::Tool::kDisc: {
      const auto& d = t.disc();
      const std::string q = p + ".disc";
      range(q + ".diameter_m", d.diameter_m(), 0.05, 1, "m", true);
      range(q + ".back_diameter_m", d.back_diameter_m(), 0.01, 1, "m", true);
      if (d.diameter_m() > 0 && d.back_diameter_m() >= d.diameter_m()) {
        fail(q + ".back_diameter_m",
             "= " + num(d.back_diameter_m()) +
                 " must be smaller than diameter_m = " + num(d.diameter_m()));
      }
      range(q + ".thickness_m", d.thickness_m(), 0.001, 0.05, "m", true);
      range(q + ".imposed_spin_rad_s", d.imposed_spin_rad_s(), 0, 1000, "rad/s");
      range(q + ".bearing_friction_torque_nm", d.bearing_friction_torque_nm(), 0, 50, "N m");
      range(q + ".moment_of_inertia_kg_m2", d.moment_of_inertia_kg_m2(), 1e-4, 10, "kg m2", true);
      range(q + ".lateral_offset_m", d.lateral_offset_m(), -0.2, 0.2, "m");
      if (!d.tilt_pivot().empty()) {
        try {
          (void)furrow::scenarios::parse_tilt_pivot(d.tilt_pivot());
        } catch (const std::invalid_argument& e) {
          fail(q + ".tilt_pivot", e.what());
        }
      }
      return;
    }
    case furrow::v1::Tool::kHoe: {
      const auto& h = t.hoe();
      const std::string q = p + ".hoe";
      bool known = h.preset().empty();
      for (const char* k : kHoePresets) known = known || h.preset() == k;
      if (!known) {
        fail(q + ".preset", "unknown preset " + quoted(h.preset()) +
                                "; allowed: single_shoot_spread, double_shoot_side_band, "
                                "double_shoot_paired_row, triple_shoot, or empty for custom");
      }
      const bool custom = h.preset().empty();
      namespace r = furrow::scenarios::ranges;
      range(q + ".point_width_m", h.point_width_m(), r::kHoePointWidthM, "m", !custom);
      range(q + ".rake_deg", h.rake_deg(), r::kHoeRakeDeg, "deg", true);
      range(q + ".point_height_m", h.point_height_m(), r::kHoePointHeightM, "m", true);
      range(q + ".wing_width_left_m", h.wing_width_left_m(), r::kHoeWingWidthM, "m");
      range(q + ".wing_width_right_m", h.wing_width_right_m(), r::kHoeWingWidthM, "m");
      range(q + ".wing_sweep_deg", h.wing_sweep_deg(), r::kHoeWingSweepDeg, "deg");
      range(q + ".wing_tilt_deg", h.wing_tilt_deg(), r::kHoeWingTiltDeg, "deg");
      return;
    }
    case furrow::v1::Tool::kBlade: {
      const auto& b = t.blade();
      const std::string q = p + ".blade";
      range(q + ".width_m", b.width_m(), 0.01, 1, "m");
      range(q + ".rake_deg", b.rake_deg(), 20, 90, "deg", true);
      range(q + ".thickness_m", b.thickness_m(), 0.001, 0.05, "m", true);
      return;
    }
    case furrow::v1::Tool::kVane: {
      const auto& v = t.vane();
      const std::string q = p + ".vane";
      range(q + ".blade_count", v.blade_count(), 2, 8, "", true);
      range(q + ".blade_width_m", v.blade_width_m(), 0.001, 0.1, "m", true);
      range(q + ".blade_height_m", v.blade_height_m(), 0.005, 0.3, "m", true);
      range(q + ".blade_thickness_m", v.blade_thickness_m(), 0.0005, 0.02, "m", true);
      range(q + ".insertion_speed_m_s", v.insertion_speed_m_s(), 0.01, 2, "m/s", true);
      range(q + ".rotation_rpm", v.rotation_rpm(), 0.01, 100, "rpm", true);
      range(q + ".rotation_deg", v.rotation_deg(), 1, 360, "deg", true);
      range(q + ".can_radius_m", v.can_radius_m(), 0.01, 0.5, "m", true);
      // The blades turn inside the can: their radial extent must leave room for the soil.
      const double blade_w =
          v.blade_width_m() > 0 ? v.blade_width_m() : furrow::scenarios::VaneTool{}.blade_width_m;
      if (v.can_radius_m() > 0 && !(v.can_radius_m() > 2 * blade_w)) {
        fail(q + ".can_radius_m", "= " + num(v.can_radius_m()) +
                                      " m must exceed twice the blades' radial extent (" +
                                      num(blade_w) + " m): the vane turns inside the can");
      }
      range(q + ".insertion_modulus_pa", v.insertion_modulus_pa(), 1e3, 1e10, "Pa", true);
      return;
    }
    case furrow::v1::Tool::kMesh: {
      const auto& m = t.mesh();
      const std::string q = p + ".mesh";
      check_text(q + ".name", m.name(), 200);
      range(q + ".unit_m", m.unit_m(), 1e-6, 1, "m per STL unit (0.001 for mm files)");
      check_stl(m.stl(), q + ".stl");
      return;
    }
    case furrow::v1::Tool::KIND_NOT_SET:
      fail(p, "no tool given; set one of " + furrow::scenarios::tool_kind_names_text());
  }
}

void check_point(const furrow::v1::OperatingPoint& o, const std::string& p, bool vane) {
  range(p + ".gang_angle_deg", o.gang_angle_deg(), furrow::scenarios::ranges::kGangAngleDeg, "deg");
  range(p + ".tilt_angle_deg", o.tilt_angle_deg(), furrow::scenarios::ranges::kTiltAngleDeg, "deg");
  // A vane is inserted and turned: depth and speed of travel do not apply to it.
  range(p + ".depth_m", o.depth_m(), 0.001, 0.3, "m", vane);
  range(p + ".speed_m_s", o.speed_m_s(), 0.01, 10, "m/s", vane);
}

void check_model(const furrow::v1::ModelOptions& m, const std::string& p) {
  for (int i = 0; i < m.effects_size(); ++i) {
    const auto& e = m.effects(i);
    const std::string q = p + ".effects[" + std::to_string(i) + "]";
    const std::string f = q + ".value";
    // The one effect table (furrow/scenarios/effects.h) says what each effect may be set to.
    const auto* row = furrow::scenarios::effect_by_proto_number(e.effect());
    if (!row) fail(q + ".effect", "unknown or unset effect " + std::to_string(e.effect()));
    const std::string unit = row->unit == "1" ? "" : std::string(row->unit);
    finite(f, e.value());
    if (row->is_switch && e.value() < 0) continue;  // negative: the switch off (the baseline)
    range(f, e.value(), row->accepted,
          (unit + (row->is_switch ? std::string(" (or < 0 for off)") : "")).c_str());
  }
  range(p + ".timestep_safety_factor", m.timestep_safety_factor(), 0.05, 1, "", true);
}

void check_measure(const furrow::v1::MeasureSpec& m, const std::string& p) {
  range(p + ".history_every_n_steps", m.history_every_n_steps(), 1, 100000, "steps", true);
  range(p + ".disturbed_threshold_m", m.disturbed_threshold_m(), 1e-4, 0.1, "m", true);
}

void check_fidelity(Fidelity f, const std::string& p) {
  if (!furrow::v1::Fidelity_IsValid(f)) {
    fail(p,
         "unknown fidelity " + std::to_string(f) + "; allowed: mini, test, coarse, medium, paper");
  }
}

void check_particles(const furrow::scenarios::Bed& bed, const std::string& fidelity,
                     const std::string& p) {
  const std::int64_t n = estimated_particles(bed);
  if (n > kMaxParticles) {
    std::ostringstream s;
    s << "= " << bed.soil.particle_diameter_m << " with bed_depth_m " << bed.bed_depth_m
      << " in a " << bed.bin_width_m << " x " << bed.bin_length_m << " m bin at fidelity "
      << fidelity << " gives about " << static_cast<double>(n) << " particles; allowed up to "
      << kMaxParticles << " (use larger particles or a coarser fidelity)";
    fail(p + ".particle_diameter_m", s.str());
  }
}

// The bed the tool was placed in, for a message about the fit (the server adds the grid point).
std::string in_bed(const furrow::scenarios::ScenarioSpec& s) {
  std::ostringstream m;
  m << "at fidelity " << s.fidelity << " (bin " << s.bed.bin_width_m << " x " << s.bed.bin_length_m
    << " m, bed " << s.bed.bed_depth_m << " m deep): ";
  return m.str();
}

// The field path a scenario's message starts with ("point.depth_m = ...", "tool.hoe.rake_deg must
// ...", "tool.disc: ..."), under the run's prefix; the tool as a whole when it names none.
std::string scenario_field(const std::string& message, const std::string& p) {
  std::size_t n = 0;
  while (n < message.size() && (std::islower(static_cast<unsigned char>(message[n])) ||
                                message[n] == '_' || message[n] == '.'))
    ++n;
  const std::string head = message.substr(0, n);
  if (head.rfind("point.", 0) == 0 || head.rfind("tool.", 0) == 0) return p + "." + head;
  return p + ".tool";
}

// The tool placed in its bin by the worker's own rules (furrow/scenarios/placement.h): a tool
// deeper than its bed, wider than its bin or too long for a steady window is refused here, not
// after the worker has made the bed.
void check_tool_fits(const furrow::v1::RunSpec& run, const furrow::scenarios::ScenarioSpec& s,
                     const std::string& p) {
  if (run.tool().has_vane()) return;
  // The last mesh parsed on this thread: a study's expanded runs share their tool's STL, which
  // may be 64 MiB, so the server parses it once per study rather than once per grid point.
  // Kept by the STL's hash and size, not a copy of it (the worker places the mesh again anyway).
  struct ParsedMesh {
    std::size_t hash = 0, bytes = 0;
    double unit_m = 0;
    std::vector<furrow::dem::Triangle> triangles;
  };
  thread_local ParsedMesh last;
  const std::vector<furrow::dem::Triangle>* parsed = nullptr;
  try {
    if (s.tool.kind == furrow::scenarios::ToolKind::kMesh) {
      const std::size_t hash = std::hash<std::string>{}(s.tool.mesh.stl);
      if (last.hash != hash || last.bytes != s.tool.mesh.stl.size() ||
          last.unit_m != s.tool.mesh.unit_m || last.triangles.empty()) {
        last = ParsedMesh{};
        last.triangles = furrow::dem::parse_stl(s.tool.mesh.stl, s.tool.mesh.unit_m, "tool.mesh");
        last.hash = hash;
        last.bytes = s.tool.mesh.stl.size();
        last.unit_m = s.tool.mesh.unit_m;
      }
      parsed = &last.triangles;
    }
    furrow::scenarios::PlacedTool placed = furrow::scenarios::place_tool(s, parsed);
    furrow::scenarios::plan_travel(s.bed, placed.place);
  } catch (const furrow::scenarios::ToolDoesNotFit& e) {
    fail(p + ".soil." + e.bin_field(), in_bed(s) + e.what());
  } catch (const std::invalid_argument& e) {
    fail(scenario_field(e.what(), p), in_bed(s) + e.what());
  }
}

void check_axis(const google::protobuf::RepeatedField<double>& values, const std::string& field,
                double lo, double hi, const char* unit) {
  if (values.size() > kMaxAxisValues) {
    fail(field, "has " + std::to_string(values.size()) + " values; allowed up to " +
                    std::to_string(kMaxAxisValues));
  }
  for (int i = 0; i < values.size(); ++i) {
    range(field + "[" + std::to_string(i) + "]", values[i], lo, hi, unit);
    for (int j = 0; j < i; ++j) {
      if (values[j] == values[i]) {
        fail(field + "[" + std::to_string(i) + "]",
             "= " + num(values[i]) + " repeats " + field + "[" + std::to_string(j) +
                 "]; each value once (a repeated point would run the same simulation twice)");
      }
    }
  }
}

}  // namespace

std::int64_t estimated_particles(const furrow::scenarios::Bed& bed) {
  const double depth = bed.bed_depth_m, d = bed.soil.particle_diameter_m;
  const double volume = bed.cylinder ? M_PI * bed.bin_width_m * bed.bin_width_m / 4 * depth
                                     : bed.bin_width_m * bed.bin_length_m * depth;
  constexpr double kPacking = 0.6;  // random close packing of near-monodisperse spheres
  const double sphere = M_PI / 6 * d * d * d;
  return static_cast<std::int64_t>(volume * kPacking / sphere);
}

namespace {

using StlTriangle = std::array<double, 9>;  // three vertices, x y z each

// A mesh must have a surface: an STL whose every triangle has zero area (all vertices equal, or
// each triangle's on a line) parses but has nothing to push soil with, and the worker would only
// find out after preparing the bed. Zero: below 1e-12 of the mesh's bounding box squared.
void check_stl_surface(const std::vector<StlTriangle>& tris, const std::string& field) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const auto& t : tris)
    for (int k = 0; k < 9; ++k) {
      lo[k % 3] = std::min(lo[k % 3], t[static_cast<std::size_t>(k)]);
      hi[k % 3] = std::max(hi[k % 3], t[static_cast<std::size_t>(k)]);
    }
  const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  for (const auto& t : tris) {
    const double u[3] = {t[3] - t[0], t[4] - t[1], t[5] - t[2]};
    const double v[3] = {t[6] - t[0], t[7] - t[1], t[8] - t[2]};
    const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0]};
    const double twice_area = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    if (size > 0 && twice_area > 1e-12 * size * size) return;
  }
  fail(field, "is a degenerate mesh: all " + std::to_string(tris.size()) +
                  " triangles have zero area (bounding box " + num(size) +
                  " across in the file's units); the tool needs a surface");
}

}  // namespace

std::int64_t check_stl(const std::string& stl, const std::string& field) {
  if (stl.empty()) fail(field, "is empty; give the STL file's bytes");
  if (static_cast<std::int64_t>(stl.size()) > kMaxStlBytes) {
    fail(field, "is " + std::to_string(stl.size()) + " bytes; allowed up to " +
                    std::to_string(kMaxStlBytes));
  }
  // Binary STL: 80-byte header, uint32 triangle count, 50 bytes per triangle. Its header may
  // start with "solid" too, so the size test comes first.
  if (stl.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, stl.data() + 80, 4);
    if (stl.size() == 84 + 50ull * n) {
      if (n == 0) fail(field, "binary STL with no triangles");
      if (n > kMaxStlTriangles) {
        fail(field, "has " + std::to_string(n) + " triangles; allowed up to " +
                        std::to_string(kMaxStlTriangles));
      }
      std::vector<StlTriangle> tris(n);
      for (std::uint32_t t = 0; t < n; ++t) {
        float v[12];
        std::memcpy(v, stl.data() + 84 + 50ull * t, sizeof v);
        for (float x : v) {
          if (!std::isfinite(x)) {
            fail(field, "triangle " + std::to_string(t) + " has a non-finite coordinate");
          }
        }
        for (int k = 0; k < 9; ++k) tris[t][static_cast<std::size_t>(k)] = v[3 + k];  // skip the normal
      }
      check_stl_surface(tris, field);
      return n;
    }
  }
  // ASCII STL: solid ... facet normal / outer loop / 3 x vertex / endloop / endfacet ... endsolid
  std::istringstream in(stl);
  std::string word;
  if (!(in >> word) || word != "solid") {
    fail(field,
         "is not a valid STL: neither a binary STL (80-byte header, count, 50 bytes per "
         "triangle) nor ASCII starting with 'solid'");
  }
  std::getline(in, word);  // solid name
  std::int64_t triangles = 0;
  std::vector<StlTriangle> tris;
  StlTriangle tri{};
  auto expect = [&](const char* w) {
    std::string got;
    if (!(in >> got) || got != w) {
      fail(field, "malformed ASCII STL near triangle " + std::to_string(triangles) +
                      ": expected '" + w + "', got '" + got + "'");
    }
  };
  auto numbers = [&](int count, double* out) {
    for (int i = 0; i < count; ++i) {
      std::string tok;
      in >> tok;
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (tok.empty() || *end != '\0' || !std::isfinite(v)) {
        fail(field, "malformed ASCII STL near triangle " + std::to_string(triangles) +
                        ": bad number '" + tok + "'");
      }
      if (out) out[i] = v;
    }
  };
  while (in >> word) {
    if (word == "endsolid") {
      if (triangles == 0) fail(field, "ASCII STL with no triangles");
      check_stl_surface(tris, field);
      return triangles;
    }
    if (word != "facet") {
      fail(field, "malformed ASCII STL: expected 'facet' or 'endsolid', got '" + word + "'");
    }
    expect("normal");
    numbers(3, nullptr);
    expect("outer");
    expect("loop");
    for (int k = 0; k < 3; ++k) {
      expect("vertex");
      numbers(3, tri.data() + 3 * k);
    }
    expect("endloop");
    expect("endfacet");
    tris.push_back(tri);
    if (++triangles > kMaxStlTriangles) {
      fail(field, "has more than " + std::to_string(kMaxStlTriangles) + " triangles");
    }
  }
  fail(field, "malformed ASCII STL: missing 'endsolid'");
}

namespace {

// The set string or bytes field with the most bytes, anywhere in `m` (its path below `prefix`).
void largest_field(const google::protobuf::Message& m, const std::string& prefix,
                   std::string& path, std::size_t& bytes) {
  const auto* refl = m.GetReflection();
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  refl->ListFields(m, &fields);
  using FD = google::protobuf::FieldDescriptor;
  for (const auto* f : fields) {
    const std::string q = prefix.empty() ? f->name() : prefix + "." + f->name();
    const int n = f->is_repeated() ? refl->FieldSize(m, f) : 1;
    for (int i = 0; i < n; ++i) {
      const std::string qi = f->is_repeated() ? q + "[" + std::to_string(i) + "]" : q;
      if (f->cpp_type() == FD::CPPTYPE_MESSAGE) {
        largest_field(f->is_repeated() ? refl->GetRepeatedMessage(m, f, i) : refl->GetMessage(m, f),
                      qi, path, bytes);
      } else if (f->cpp_type() == FD::CPPTYPE_STRING) {
        std::string scratch;
        const std::string& v = f->is_repeated()
                                   ? refl->GetRepeatedStringReference(m, f, i, &scratch)
                                   : refl->GetStringReference(m, f, &scratch);
        if (v.size() > bytes) {
          bytes = v.size();
          path = qi;
        }
      }
    }
  }
}

}  // namespace

void check_message_size(const google::protobuf::Message& message, const std::string& what) {
  const std::size_t size = message.ByteSizeLong();
  if (size <= static_cast<std::size_t>(kMaxMessageBytes)) return;
  std::string path;
  std::size_t bytes = 0;
  largest_field(message, what, path, bytes);
  if (path.empty()) path = what;
  fail(path, "is " + std::to_string(bytes) + " bytes, and the whole message " +
                 std::to_string(size) + "; a message may be at most " +
                 std::to_string(kMaxMessageBytes) + " bytes (80 MiB)");
}

void reject_unknown_fields(const google::protobuf::Message& message, const std::string& prefix) {
  const auto* refl = message.GetReflection();
  const auto& unknown = refl->GetUnknownFields(message);
  if (!unknown.empty()) {
    fail(prefix, "unknown field number " + std::to_string(unknown.field(0).number()) +
                     " (client and server disagree on the contract)");
  }
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  refl->ListFields(message, &fields);
  for (const auto* f : fields) {
    if (f->cpp_type() != google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) continue;
    const std::string q = prefix.empty() ? f->name() : prefix + "." + f->name();
    if (f->is_repeated()) {
      for (int i = 0; i < refl->FieldSize(message, f); ++i) {
        reject_unknown_fields(refl->GetRepeatedMessage(message, f, i),
                              q + "[" + std::to_string(i) + "]");
      }
    } else {
      reject_unknown_fields(refl->GetMessage(message, f), q);
    }
  }
}

void validate_run(const furrow::v1::RunSpec& run, const std::string& p) {
  reject_unknown_fields(run, p);
  if (run.spec_version() != 0 && run.spec_version() != kSpecVersion) {
    fail(p + ".spec_version",
         "= " + std::to_string(run.spec_version()) + "; allowed " + std::to_string(kSpecVersion));
  }
  check_soil(run.soil(), p + ".soil");
  check_tool(run.tool(), p + ".tool");
  const bool vane = run.tool().has_vane();
  check_point(run.point(), p + ".point", vane);
  check_fidelity(run.fidelity(), p + ".fidelity");
  check_model(run.model(), p + ".model");
  check_measure(run.measure(), p + ".measure");
  if (vane && (run.soil().has_bin_length_m() || run.soil().has_bin_width_m() ||
               run.soil().has_bin_height_m())) {
    fail(p + ".soil.bin_length_m",
         "bin_length_m, bin_width_m and bin_height_m set the bin of a travelling tool; the vane "
         "runs in a can (tool.vane.can_radius_m, default the study's 75 mm)");
  }
  // The run as the worker will build it (the one builder): its bed and the tool in it.
  furrow::scenarios::ScenarioSpec scenario;
  try {
    scenario = to_scenario(run);
  } catch (const std::invalid_argument& e) {
    fail(scenario_field(e.what(), p), e.what());
  }
  check_particles(scenario.bed, fidelity_name(run.fidelity()), p + ".soil");
  check_tool_fits(run, scenario, p);
}

void validate_study(const furrow::v1::StudySpec& s) {
  reject_unknown_fields(s, "");
  if (s.spec_version() != 0 && s.spec_version() != kSpecVersion) {
    fail("spec_version",
         "= " + std::to_string(s.spec_version()) + "; allowed " + std::to_string(kSpecVersion));
  }
  check_text("name", s.name(), 200);
  if (!furrow::v1::StudyKind_IsValid(s.kind()) || s.kind() == furrow::v1::STUDY_KIND_UNSPECIFIED) {
    fail("kind", "must be one of sweep, comparison, calibration, validation, loop");
  }
  range("priority", s.priority(), -100, 100, "");
  check_soil(s.soil(), "soil");
  check_fidelity(s.fidelity(), "fidelity");
  check_model(s.model(), "model");
  check_measure(s.measure(), "measure");
  for (int i = 0; i < s.tools_size(); ++i)
    check_tool(s.tools(i), "tools[" + std::to_string(i) + "]");

  const auto& g = s.grid();
  namespace r = furrow::scenarios::ranges;
  check_axis(g.gang_angle_deg(), "grid.gang_angle_deg", r::kGangAngleDeg.lo, r::kGangAngleDeg.hi,
             "deg");
  check_axis(g.tilt_angle_deg(), "grid.tilt_angle_deg", r::kTiltAngleDeg.lo, r::kTiltAngleDeg.hi,
             "deg");
  check_axis(g.depth_m(), "grid.depth_m", 0.001, 0.3, "m");
  check_axis(g.speed_m_s(), "grid.speed_m_s", 0.01, 10, "m/s");
  range("grid.base.gang_angle_deg", g.base().gang_angle_deg(), r::kGangAngleDeg, "deg");
  range("grid.base.tilt_angle_deg", g.base().tilt_angle_deg(), r::kTiltAngleDeg, "deg");
  range("grid.base.depth_m", g.base().depth_m(), 0.001, 0.3, "m", true);
  range("grid.base.speed_m_s", g.base().speed_m_s(), 0.01, 10, "m/s", true);
  auto axis = [](int n) { return static_cast<double>(n > 0 ? n : 1); };
  const double runs = axis(g.gang_angle_deg_size()) * axis(g.tilt_angle_deg_size()) *
                      axis(g.depth_m_size()) * axis(g.speed_m_s_size()) * axis(s.tools_size());
  if (runs > kMaxRunsPerStudy) {
    fail("grid",
         "expands to " + num(runs) + " runs; allowed up to " + std::to_string(kMaxRunsPerStudy));
  }

  switch (s.kind()) {
    case furrow::v1::STUDY_KIND_SWEEP:
      if (s.tools_size() != 1) {
        fail("tools", "a sweep takes exactly one tool, got " + std::to_string(s.tools_size()));
      }
      break;
    case furrow::v1::STUDY_KIND_COMPARISON:
      if (s.tools_size() < 2) {
        fail("tools",
             "a comparison takes at least two tools, got " + std::to_string(s.tools_size()));
      }
      break;
    case furrow::v1::STUDY_KIND_CALIBRATION: {
      if (s.tools_size() != 1 || !s.tools(0).has_vane()) {
        fail("tools", "a calibration takes exactly one vane tool");
      }
      const auto& moduli = s.calibration().effective_modulus_pa();
      if (moduli.empty()) fail("calibration.effective_modulus_pa", "needs at least one modulus");
      if (moduli.size() > kMaxAxisValues)
        fail("calibration.effective_modulus_pa", "too many values");
      for (int i = 0; i < moduli.size(); ++i) {
        range("calibration.effective_modulus_pa[" + std::to_string(i) + "]", moduli[i], 1e3, 1e10,
              "Pa");
      }
      range("calibration.target_torque_nm", s.calibration().target_torque_nm(), 0, 1e4, "N m");
      break;
    }
    case furrow::v1::STUDY_KIND_VALIDATION:
      if (s.validation_dataset_id().empty()) {
        fail("validation_dataset_id", "is required for a validation study");
      }
      break;
    case furrow::v1::STUDY_KIND_LOOP: {
      const auto& l = s.loop();
      if (l.dataset_id().empty()) fail("loop.dataset_id", "is required for a loop study");
      range("loop.replicate_seeds", l.replicate_seeds(), 1, 8, "", true);
      range("loop.default_relative_uncertainty", l.default_relative_uncertainty(), 0.01, 1, "",
            true);
      range("loop.max_effects", l.max_effects(), 0, 3, "");
      range("loop.sensitivity_beds", l.sensitivity_beds(), 0, 8, "", true);
      for (int i = 0; i < l.candidates_size(); ++i) {
        if (l.candidates(i) == furrow::v1::EFFECT_UNSPECIFIED ||
            !furrow::v1::Effect_IsValid(l.candidates(i))) {
          fail("loop.candidates[" + std::to_string(i) + "]", "unknown effect");
        }
      }
      break;
    }
    default:
      break;
  }
  // Every point the sweep or comparison will run, with the bed-depth and particle checks, but
  // only where the points do not come from a dataset.
  if (s.kind() == furrow::v1::STUDY_KIND_SWEEP || s.kind() == furrow::v1::STUDY_KIND_COMPARISON ||
      s.kind() == furrow::v1::STUDY_KIND_CALIBRATION) {
    const auto runs_list = expand(s);
    for (size_t i = 0; i < runs_list.size(); ++i) {
      try {
        validate_run(runs_list[i], "run");
      } catch (const InvalidSpec& e) {
        // Map the run's field back onto the study's names so the user finds it.
        std::string field = e.field();
        std::string msg = e.what();
        const std::string where =
            " (in run " + std::to_string(i) + ", " + runs_list[i].label() + ")";
        if (field.rfind("run.point.", 0) == 0) {
          const std::string axis_name = field.substr(10);
          throw InvalidSpec("grid." + axis_name, "grid." + msg.substr(10) + where);
        }
        if (field.rfind("run.", 0) == 0) {
          throw InvalidSpec(field.substr(4), msg.substr(4) + where);
        }
        throw;
      }
    }
  }
}

void validate_dataset(const furrow::v1::Dataset& d) {
  reject_unknown_fields(d, "dataset");
  if (d.name().empty()) fail("dataset.name", "is required");
  check_text("dataset.name", d.name(), 200);
  check_text("dataset.description", d.description(), 4000, true);
  if (d.comments_size() > 1000) fail("dataset.comments", "has more than 1000 lines");
  for (int i = 0; i < d.comments_size(); ++i)
    check_text("dataset.comments[" + std::to_string(i) + "]", d.comments(i), 4000);
  check_soil(d.soil(), "dataset.soil");
  if (d.rows().empty()) fail("dataset.rows", "needs at least one row");
  // A named row may share its point with another named row (the study's two PFC values for one
  // point are two rows); rows without a name are keyed by their tool and point, so a second value
  // for one output there is a mistake, not a second observation.
  std::set<std::string> ids;
  std::set<std::tuple<std::string, std::string, double, double, double, double, std::string>> seen;
  static const char* kOutputs[] = {"draft_n",        "vertical_n",    "lateral_n",
                                   "throw_total_m",  "throw_left_m",  "throw_right_m",
                                   "throw_height_m", "peak_torque_nm"};
  for (int i = 0; i < d.rows_size(); ++i) {
    const auto& r = d.rows(i);
    const std::string p = "dataset.rows[" + std::to_string(i) + "]";
    check_text(p + ".row_id", r.row_id(), 200);
    if (!r.row_id().empty() && !ids.insert(r.row_id()).second)
      fail(p + ".row_id", quoted(r.row_id()) + " names two rows; one row per row_id");
    bool known_tool = r.tool() == "disc" || r.tool() == "blade" || r.tool() == "vane";
    for (const char* k : kHoePresets) known_tool = known_tool || r.tool() == k;
    if (!known_tool) {
      fail(p + ".tool", (r.tool().empty() ? std::string("is required") : "is " + quoted(r.tool())) +
                            "; allowed: disc, blade, vane, single_shoot_spread, "
                            "double_shoot_side_band, double_shoot_paired_row, triple_shoot");
    }
    check_soil_preset(p + ".soil", r.soil());
    const bool vane = r.tool() == "vane";
    if (r.mean_over_size() > 0) {
      if (r.has_point())
        fail(p + ".point", "is set beside mean_over; a mean row gives its points in mean_over only");
      if (r.mean_over_size() < 2)
        fail(p + ".mean_over", "has 1 point; a mean row needs 2 or more (one point: use point)");
      if (r.mean_over_size() > 64) fail(p + ".mean_over", "has more than 64 points");
      for (int k = 0; k < r.mean_over_size(); ++k)
        check_point(r.mean_over(k), p + ".mean_over[" + std::to_string(k) + "]", vane);
    } else {
      check_point(r.point(), p + ".point", vane);
    }
    if (r.measurements().empty()) fail(p + ".measurements", "needs at least one measured output");
    std::set<std::string> outputs;
    for (int j = 0; j < r.measurements_size(); ++j) {
      const auto& m = r.measurements(j);
      const std::string q = p + ".measurements[" + std::to_string(j) + "]";
      bool known = false;
      for (const char* k : kOutputs) known = known || m.output() == k;
      if (!known) {
        fail(q + ".output", "unknown output " + quoted(m.output()) +
                                "; allowed: draft_n, vertical_n, lateral_n, throw_total_m, "
                                "throw_left_m, throw_right_m, throw_height_m, peak_torque_nm");
      }
      const auto& o = r.point();
      if (!outputs.insert(m.output()).second ||
          (r.row_id().empty() && r.mean_over_size() == 0 &&
           !seen.insert({r.tool(), r.soil(), o.gang_angle_deg(), o.tilt_angle_deg(), o.depth_m(),
                         o.speed_m_s(), m.output()})
                .second)) {
        fail(q + ".output",
             quoted(m.output()) +
                 " is given twice for this row; one value per output and row (repeated "
                 "measurements go in count and sd; a second source at the same point is a "
                 "second row with its own row_id)");
      }
      finite(q + ".value", m.value());
      range(q + ".sd", m.sd(), 0, 1e12, "");
      range(q + ".standard_error", m.standard_error(), 0, 1e12, "");
      range(q + ".count", m.count(), 0, 1e9, "");
      check_text(q + ".note", m.note(), 1000);
    }
  }
}

}  // namespace furrow::spec
