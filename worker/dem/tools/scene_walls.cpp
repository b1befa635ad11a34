// The `walls` section: geometry by type, pose, motion, material and moment reference.
#include <cctype>
#include <stdexcept>

#include "furrow/dem/mesh_io.h"
#include "scene_parts.h"
#include "yaml_fields.h"

namespace furrow::dem::scene {
namespace {

void require(bool ok, const std::string& path, const std::string& what) {
  if (!ok) throw std::invalid_argument("scene: " + path + ": " + what);
}

double need(const YAML::Node& n, const std::string& path, const char* key) {
  require(static_cast<bool>(n[key]), path, std::string("needs '") + key + "'");
  return get_double(n[key], path + "." + key);
}

Vec3 need_vec(const YAML::Node& n, const std::string& path, const char* key) {
  require(static_cast<bool>(n[key]), path, std::string("needs '") + key + "'");
  return get_vec3(n[key], path + "." + key);
}

}  // namespace

WallSpec parse_wall(const YAML::Node& n, const std::string& path, const std::string& base_dir,
                    const ModelParams& model, std::size_t index) {
  require_map(n, path);
  require(static_cast<bool>(n["type"]), path,
          "needs 'type' (plane, box, block, cylinder, disc or mesh)");
  WallSpec w;
  w.type = get_string(n["type"], path + ".type");
  w.name = n["name"] ? get_string(n["name"], path + ".name") : "wall" + std::to_string(index);
  for (char c : w.name)
    require(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-', path + ".name",
            "'" + w.name + "' may use only letters, digits, '_' and '-' (it names output files)");
  require(!w.name.empty(), path + ".name", "must not be empty");
  const std::string g = path;  // geometry keys sit beside the common ones
  try {
    if (w.type == "plane") {
      check_keys(n, path,
                 {"type", "name", "pose", "motion", "material", "reference_point", "normal"});
      w.geometry = make_plane(n["normal"] ? get_vec3(n["normal"], g + ".normal") : Vec3{0, 0, 1});
    } else if (w.type == "box") {
      check_keys(n, path,
                 {"type", "name", "pose", "motion", "material", "reference_point", "lo", "hi",
                  "open_top"});
      bool open_top = false;
      read(n, g, "open_top", open_top);
      w.geometry = make_box_interior(need_vec(n, g, "lo"), need_vec(n, g, "hi"), open_top);
    } else if (w.type == "block") {
      check_keys(n, path,
                 {"type", "name", "pose", "motion", "material", "reference_point", "half_extents"});
      w.geometry = make_block(need_vec(n, g, "half_extents"));
    } else if (w.type == "cylinder") {
      check_keys(
          n, path,
          {"type", "name", "pose", "motion", "material", "reference_point", "radius", "height"});
      w.geometry = make_cylinder_interior(need(n, g, "radius"), need(n, g, "height"));
    } else if (w.type == "disc") {
      check_keys(n, path,
                 {"type", "name", "pose", "motion", "material", "reference_point", "face_radius",
                  "back_radius", "thickness"});
      w.geometry =
          make_disc(need(n, g, "face_radius"), need(n, g, "back_radius"), need(n, g, "thickness"));
    } else if (w.type == "mesh") {
      check_keys(n, path,
                 {"type", "name", "pose", "motion", "material", "reference_point", "file", "unit",
                  "container", "smooth_angle_deg", "weld_tolerance_m"});
      require(static_cast<bool>(n["file"]), g, "needs 'file' (an STL file)");
      require(static_cast<bool>(n["unit"]), g,
              "needs 'unit': metres per STL file unit (1 for metres, 0.001 for millimetres)");
      MeshOptions o;
      read(n, g, "container", o.container);
      read(n, g, "smooth_angle_deg", o.smooth_angle_deg);
      read(n, g, "weld_tolerance_m", o.weld_tolerance_m);
      const std::string file = resolve(base_dir, get_string(n["file"], g + ".file"));
      w.geometry = make_mesh(read_stl(file, get_double(n["unit"], g + ".unit")), o);
    } else {
      require(
          false, path + ".type",
          "unknown wall type '" + w.type + "' (allowed: plane, box, block, cylinder, disc, mesh)");
    }
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind("scene:", 0) == 0) throw;
    throw std::invalid_argument("scene: " + path + " (" + w.type + "): " + what);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument("scene: " + path + ": " + e.what());
  }

  if (const YAML::Node p = n["pose"]) {
    const std::string pp = path + ".pose";
    check_keys(p, pp, {"origin", "axis_x", "axis_y"});
    read(p, pp, "origin", w.pose.origin);
    read(p, pp, "axis_x", w.pose.axis_x);
    read(p, pp, "axis_y", w.pose.axis_y);
  }
  if (const YAML::Node m = n["motion"]) {
    const std::string mp = path + ".motion";
    check_keys(
        m, mp,
        {"velocity", "spin_axis", "spin_rate", "free_spin", "moment_of_inertia", "bearing_torque"});
    read(m, mp, "velocity", w.motion.velocity);
    read(m, mp, "spin_axis", w.motion.spin_axis);
    read(m, mp, "spin_rate", w.motion.spin_rate);
    read(m, mp, "free_spin", w.motion.free_spin);
    read(m, mp, "moment_of_inertia", w.motion.moment_of_inertia);
    read(m, mp, "bearing_torque", w.motion.bearing_torque);
    require(!w.motion.free_spin || w.motion.moment_of_inertia > 0, mp + ".moment_of_inertia",
            "must be > 0 (kg m^2) for a free-spinning wall");
    require(w.motion.bearing_torque >= 0, mp + ".bearing_torque", "must be >= 0 (N m)");
  }
  w.material = n["material"] ? parse_linear(n["material"], path + ".material", model.ball_wall)
                             : model.ball_wall;
  if (n["reference_point"]) {
    w.fixed_reference = true;
    w.reference = get_vec3(n["reference_point"], path + ".reference_point");
  }
  return w;
}

}  // namespace furrow::dem::scene
