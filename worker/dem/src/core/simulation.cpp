// The public Simulation API over the private Impl (scene set-up, stepping, state access).
#include "furrow/dem/simulation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/state.h"
#include "walls/pose.h"

namespace furrow::dem {

using detail::Bond;

using detail::load3;
using detail::store3;

namespace {

void validate(const ModelParams& p) {
  auto pos = [](double v, const char* f) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(f) + " must be finite and > 0, got " +
                                  std::to_string(v));
  };
  auto nonneg = [](double v, const char* f) {
    if (!(v >= 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(f) + " must be finite and >= 0, got " +
                                  std::to_string(v));
  };
  for (const auto* c : {&p.ball_ball, &p.ball_wall}) {
    const char* k = c == &p.ball_ball ? "ball_ball" : "ball_wall";
    pos(c->effective_modulus_pa, (std::string(k) + ".effective_modulus_pa").c_str());
    pos(c->stiffness_ratio, (std::string(k) + ".stiffness_ratio").c_str());
    nonneg(c->friction, (std::string(k) + ".friction").c_str());
    nonneg(c->normal_damping_ratio, (std::string(k) + ".normal_damping_ratio").c_str());
    nonneg(c->shear_damping_ratio, (std::string(k) + ".shear_damping_ratio").c_str());
    nonneg(c->adhesion_pa, (std::string(k) + ".adhesion_pa").c_str());
    if (c->dashpot_mode < 0 || c->dashpot_mode > 3)
      throw std::invalid_argument(std::string(k) + ".dashpot_mode must be in 0..3, got " +
                                  std::to_string(c->dashpot_mode));
  }
  nonneg(p.bond.effective_modulus_pa, "bond.effective_modulus_pa");
  pos(p.bond.stiffness_ratio, "bond.stiffness_ratio");
  pos(p.bond.radius_multiplier, "bond.radius_multiplier");
  nonneg(p.bond.tensile_strength_pa, "bond.tensile_strength_pa");
  nonneg(p.bond.cohesion_pa, "bond.cohesion_pa");
  if (!(p.bond.friction_angle_deg >= 0 && p.bond.friction_angle_deg < 90))
    throw std::invalid_argument("bond.friction_angle_deg must be in [0, 90), got " +
                                std::to_string(p.bond.friction_angle_deg));
  if (!(p.bond.moment_factor >= 0 && p.bond.moment_factor <= 1))
    throw std::invalid_argument("bond.moment_factor must be in [0, 1], got " +
                                std::to_string(p.bond.moment_factor));
  nonneg(p.rolling.coefficient, "rolling.coefficient");
  nonneg(p.rolling.damping_ratio, "rolling.damping_ratio");
  if (!(p.local_damping >= 0 && p.local_damping < 1))
    throw std::invalid_argument("local_damping must be in [0, 1), got " +
                                std::to_string(p.local_damping));
  if (!(p.timestep_safety > 0 && p.timestep_safety <= 1))
    throw std::invalid_argument("timestep_safety must be in (0, 1], got " +
                                std::to_string(p.timestep_safety));
  pos(p.skin_fraction, "skin_fraction");
  nonneg(p.rate_damping_per_m_s, "rate_damping_per_m_s");
  nonneg(p.fixed_timestep_s, "fixed_timestep_s");
  nonneg(p.sleep.speed_m_s, "sleep.speed_m_s");
  nonneg(p.sleep.quiet_time_s, "sleep.quiet_time_s");
  nonneg(p.sleep.force_fraction, "sleep.force_fraction");
  nonneg(p.sleep.wake_force_fraction, "sleep.wake_force_fraction");
}

Vec3 unit(const Vec3& v, const char* field) {
  const double l = norm(v);
  if (!(l > 0) || !std::isfinite(l))
    throw std::invalid_argument(std::string(field) + " must be a finite non-zero vector");
  return v / l;
}

}  // namespace

Simulation::Simulation(const ModelParams& params) : impl_(std::make_unique<Impl>()) {
  validate(params);
  impl_->params = params;
}
Simulation::~Simulation() = default;

std::size_t Simulation::add_particle(const Vec3& x, double radius, double density, const Vec3& v) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw std::invalid_argument("particle radius must be finite and > 0 m, got " +
                                std::to_string(radius));
  if (!(density > 0) || !std::isfinite(density))
    throw std::invalid_argument("particle density must be finite and > 0 kg/m^3, got " +
                                std::to_string(density));
  auto& p = impl_->p;
  const std::size_t i = p.size();
  const double m = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  for (double c : {x.x, x.y, x.z}) p.pos.push_back(c), p.ref_pos.push_back(c);
  for (double c : {v.x, v.y, v.z}) p.vel.push_back(c);
  for (int k = 0; k < 3; ++k) p.spin.push_back(0.0), p.applied.push_back(0.0);
  p.radius.push_back(radius);
  p.mass.push_back(m);
  p.inv_mass.push_back(1.0 / m);
  p.inv_inertia.push_back(1.0 / (0.4 * m * radius * radius));
  p.id.push_back(static_cast<std::uint32_t>(i));
  p.index.push_back(static_cast<std::uint32_t>(i));
  impl_->need_rebuild = true;
  impl_->wake_all();
  return i;
}

void Simulation::remove_particles(const std::function<bool(const Vec3&, double)>& drop) {
  Impl& s = *impl_;
  auto& p = s.p;
  const std::size_t n = p.size();
  std::vector<std::int64_t> new_index(n, -1);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!drop(load3(p.pos, i), p.radius[i])) new_index[i] = static_cast<std::int64_t>(kept++);
  if (kept == n) return;
  // new ids: compacted in the order of the old ids
  std::vector<std::int64_t> new_id(n, -1);
  {
    std::size_t next = 0;
    for (std::size_t id = 0; id < n; ++id)
      if (new_index[p.index[id]] >= 0) new_id[id] = static_cast<std::int64_t>(next++);
  }
  auto compact = [&](auto& a, int stride) {
    for (std::size_t i = 0; i < n; ++i)
      if (new_index[i] >= 0)
        for (int c = 0; c < stride; ++c) a[stride * new_index[i] + c] = a[stride * i + c];
    a.resize(stride * kept);
  };
  for (std::size_t i = 0; i < n; ++i)
    if (new_index[i] >= 0) p.id[i] = static_cast<std::uint32_t>(new_id[p.id[i]]);
  compact(p.pos, 3);
  compact(p.ref_pos, 3);
  compact(p.vel, 3);
  compact(p.spin, 3);
  compact(p.applied, 3);
  compact(p.radius, 1);
  compact(p.mass, 1);
  compact(p.inv_mass, 1);
  compact(p.inv_inertia, 1);
  compact(p.id, 1);
  p.index.assign(kept, 0);
  for (std::size_t i = 0; i < kept; ++i) p.index[p.id[i]] = static_cast<std::uint32_t>(i);
  // bonds: drop those touching removed particles, renumber
  std::vector<std::int32_t> new_bond(s.bonds.size(), -1);
  std::vector<Bond> bonds;
  for (std::size_t b = 0; b < s.bonds.size(); ++b) {
    Bond bd = s.bonds[b];
    if (new_id[bd.id_a] < 0 || new_id[bd.id_b] < 0) continue;
    bd.id_a = static_cast<std::uint32_t>(new_id[bd.id_a]);
    bd.id_b = static_cast<std::uint32_t>(new_id[bd.id_b]);
    if (bd.id_a > bd.id_b) std::swap(bd.id_a, bd.id_b);
    new_bond[b] = static_cast<std::int32_t>(bonds.size());
    bonds.push_back(bd);
  }
  s.bonds.swap(bonds);
  // pairs: keep those between kept particles (history only; the rebuild makes the rest)
  detail::Pairs& C = s.pairs;
  std::size_t w = 0;
  for (std::size_t q = 0; q < C.size(); ++q) {
    if (new_index[C.i[q]] < 0 || new_index[C.j[q]] < 0) continue;
    C.i[w] = static_cast<std::uint32_t>(new_index[C.i[q]]);
    C.j[w] = static_cast<std::uint32_t>(new_index[C.j[q]]);
    for (int k = 0; k < 3; ++k) {
      if (!C.roll.empty()) C.roll[3 * w + k] = C.roll[3 * q + k];
    }
    C.place[w] = C.place[q];  // its history's place (the rebuild moves it)
    C.bond[w] = C.bond[q] >= 0 ? new_bond[C.bond[q]] : -1;
    ++w;
  }
  C.i.resize(w);
  C.j.resize(w);
  // the rows again (the rebuild reads the old list through them); still in the order of i
  C.first.assign(kept + 1, 0);
  for (std::size_t q = 0; q < w; ++q) ++C.first[C.i[q] + 1];
  for (std::size_t k = 0; k < kept; ++k) C.first[k + 1] += C.first[k];
  detail::WallCandidates& W = s.wc;
  std::size_t u = 0;
  for (std::size_t c = 0; c < W.size(); ++c) {
    if (new_index[W.particle[c]] < 0) continue;
    W.particle[u] = static_cast<std::uint32_t>(new_index[W.particle[c]]);
    W.wall[u] = W.wall[c];
    std::copy_n(W.slots.begin() + c * detail::kWallSlots, detail::kWallSlots,
                W.slots.begin() + u * detail::kWallSlots);
    ++u;
  }
  W.particle.resize(u);
  W.wall.resize(u);
  p.asleep.clear();  // the rebuild starts every ball awake
  s.rebuild();
}

std::size_t Simulation::add_wall(std::unique_ptr<Wall> wall, const WallPose& pose,
                                 const WallMotion& motion, const LinearContactParams& material) {
  if (!wall) throw std::invalid_argument("add_wall: wall must not be null");
  ModelParams check = impl_->params;
  check.ball_wall = material;
  validate(check);
  detail::WallState w;
  const Vec3 ax = unit(pose.axis_x, "WallPose.axis_x");
  const Vec3 ay = unit(pose.axis_y, "WallPose.axis_y");
  if (std::abs(dot(ax, ay)) > 1e-9)
    throw std::invalid_argument("WallPose.axis_x and axis_y must be orthogonal");
  const Vec3 az = cross(ax, ay);
  const double r0[9] = {ax.x, ay.x, az.x, ax.y, ay.y, az.y, ax.z, ay.z, az.z};
  std::copy_n(r0, 9, w.rot0);
  std::copy_n(r0, 9, w.rot);
  w.motion = motion;
  w.motion.spin_axis = unit(motion.spin_axis, "WallMotion.spin_axis");
  if (motion.free_spin && !(motion.moment_of_inertia > 0))
    throw std::invalid_argument("WallMotion.moment_of_inertia must be > 0 kg m^2 for free spin");
  if (!(motion.bearing_torque >= 0))
    throw std::invalid_argument("WallMotion.bearing_torque must be >= 0 N m");
  w.origin_base = w.origin = w.origin_ref = pose.origin;
  w.time_base = impl_->time;
  w.spin_rate = motion.spin_rate;
  w.material = material;
  const Aabb b = wall->body_bounds();
  for (double x : {b.lo.x, b.hi.x})
    for (double y : {b.lo.y, b.hi.y})
      for (double z : {b.lo.z, b.hi.z}) w.extent = std::max(w.extent, norm(Vec3{x, y, z}));
  w.geometry = std::move(wall);
  impl_->walls.push_back(std::move(w));
  impl_->need_rebuild = true;
  impl_->wake_all();
  return impl_->walls.size() - 1;
}

void Simulation::set_wall_material(std::size_t wall, const LinearContactParams& material) {
  ModelParams check = impl_->params;
  check.ball_wall = material;
  validate(check);
  impl_->walls.at(wall).material = material;
  impl_->need_rebuild = true;  // the timestep follows the stiffest spring
  impl_->wake_all();
}

const LinearContactParams& Simulation::wall_material(std::size_t wall) const {
  return impl_->walls.at(wall).material;
}

void Simulation::set_wall_motion(std::size_t wall, const WallMotion& motion) {
  detail::WallState& w = impl_->walls.at(wall);
  const Vec3 axis = unit(motion.spin_axis, "WallMotion.spin_axis");
  if (motion.free_spin && !(motion.moment_of_inertia > 0))
    throw std::invalid_argument("WallMotion.moment_of_inertia must be > 0 kg m^2 for free spin");
  // fold the rotation so far into R0; keep the rebuild reference consistent
  std::copy_n(w.rot, 9, w.rot0);
  if (norm(axis - w.motion.spin_axis) > 1e-12) impl_->need_rebuild = true;
  w.angle_ref -= w.angle;
  w.angle = 0;
  w.origin_base = w.origin;
  w.time_base = impl_->time;
  w.motion = motion;
  w.motion.spin_axis = axis;
  w.spin_rate = motion.spin_rate;
  impl_->wake_all();
}

std::size_t Simulation::install_bonds(double max_gap,
                                      const std::function<double(const Vec3&)>& scale) {
  Impl& s = *impl_;
  const ParallelBondParams& bp = s.params.bond;
  if (!(bp.effective_modulus_pa > 0))
    throw std::invalid_argument("bond.effective_modulus_pa must be > 0 Pa to install bonds");
  s.rebuild(std::max(0.0, max_gap));
  std::size_t added = 0;
  auto& P = s.p;
  for (std::size_t q = 0; q < s.pairs.size(); ++q) {
    if (s.pairs.bond[q] >= 0) continue;
    const std::uint32_t i = s.pairs.i[q], j = s.pairs.j[q];
    const Vec3 d = load3(P.pos, j) - load3(P.pos, i);
    const double dist = norm(d), ri = P.radius[i], rj = P.radius[j];
    const double gap = dist - ri - rj;
    if (gap > max_gap) continue;
    Bond b;
    b.id_a = std::min(P.id[i], P.id[j]);
    b.id_b = std::max(P.id[i], P.id[j]);
    b.radius = bp.radius_multiplier * std::min(ri, rj);
    b.area = std::numbers::pi * b.radius * b.radius;
    b.inertia = b.area * b.radius * b.radius / 4;
    b.polar = 2 * b.inertia;
    const double kn = bp.effective_modulus_pa / (ri + rj), ks = kn / bp.stiffness_ratio;
    b.kn_a = kn * b.area;
    b.ks_a = ks * b.area;
    b.kn_i = kn * b.inertia;
    b.ks_j = ks * b.polar;
    const Vec3 mid = load3(P.pos, i) + d * ((ri + 0.5 * gap) / dist);
    const double f = scale ? scale(mid) : 1.0;
    if (!(f >= 0) || !std::isfinite(f))
      throw std::invalid_argument("install_bonds: strength_scale must return a finite value >= 0");
    b.tensile_pa = bp.tensile_strength_pa * f;
    b.cohesion_pa = bp.cohesion_pa * f;
    b.tan_phi = std::tan(bp.friction_angle_deg * std::numbers::pi / 180);
    b.mcf = bp.moment_factor;
    s.pairs.bond[q] = static_cast<std::int32_t>(s.bonds.size());
    if (!s.pairs.active(q)) s.pairs.take_places_serial(q);
    s.pairs.bonded[q] = 1;
    s.bonds.push_back(b);
    ++added;
  }
  s.check_bond_consts();  // the build above ran before these bonds existed
  s.estimate_timestep();
  s.wake_all();
  return added;
}

void Simulation::zero_velocities() {
  std::fill(impl_->p.vel.begin(), impl_->p.vel.end(), 0.0);
  std::fill(impl_->p.spin.begin(), impl_->p.spin.end(), 0.0);
  impl_->wake_all();
}

void Simulation::set_velocity(std::size_t i, const Vec3& v) {
  if (i >= size()) throw std::out_of_range("set_velocity: particle index out of range");
  store3(impl_->p.vel, i, v);
  impl_->wake_all();
}
void Simulation::set_spin(std::size_t i, const Vec3& w) {
  if (i >= size()) throw std::out_of_range("set_spin: particle index out of range");
  store3(impl_->p.spin, i, w);
  impl_->wake_all();
}
void Simulation::set_applied_force(std::size_t i, const Vec3& f) {
  if (i >= size()) throw std::out_of_range("set_applied_force: particle index out of range");
  store3(impl_->p.applied, i, f);
  impl_->p.any_applied = true;
  impl_->wake_all();
}

void Simulation::set_params(const ModelParams& params) {
  validate(params);
  impl_->params = params;
  impl_->need_rebuild = true;
  impl_->wake_all();
}
const ModelParams& Simulation::params() const { return impl_->params; }

void Simulation::step(std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) impl_->step_once();
}
double Simulation::time() const { return impl_->time; }
double Simulation::timestep() const {
  if (impl_->need_rebuild) impl_->rebuild();
  return impl_->dt;
}
const StepStats& Simulation::stats() const {
  Impl& s = *impl_;
  std::size_t c = 0, w = 0;
  for (std::uint32_t a : s.pairs.place) c += a != detail::kNoPlace;
  for (std::int32_t k : s.wc.ncontacts) w += static_cast<std::size_t>(k);
  s.stats.contacts = c;
  s.stats.wall_contacts = w;
  return s.stats;
}

std::size_t Simulation::size() const { return impl_->p.size(); }
Vec3 Simulation::position(std::size_t i) const { return load3(impl_->p.pos, i); }
Vec3 Simulation::velocity(std::size_t i) const { return load3(impl_->p.vel, i); }
Vec3 Simulation::spin(std::size_t i) const { return load3(impl_->p.spin, i); }
double Simulation::radius(std::size_t i) const { return impl_->p.radius.at(i); }
double Simulation::mass(std::size_t i) const { return impl_->p.mass.at(i); }
bool Simulation::asleep(std::size_t i) const {
  const auto& a = impl_->p.asleep;
  return i < a.size() && a[i] != 0;
}
std::size_t Simulation::id(std::size_t i) const { return impl_->p.id.at(i); }
std::size_t Simulation::index_of(std::size_t id) const { return impl_->p.index.at(id); }

WallLoad Simulation::wall_load(std::size_t wall, const Vec3& ref) const {
  const detail::WallState& w = impl_->walls.at(wall);
  WallLoad l = w.load;
  l.moment = w.load.moment + cross(w.origin - ref, w.load.force);
  return l;
}
std::vector<Simulation::ParticleWallForce> Simulation::wall_particle_forces(
    std::size_t wall) const {
  const detail::Impl& m = *impl_;
  if (wall >= m.walls.size()) throw std::out_of_range("wall_particle_forces: no such wall");
  std::vector<ParticleWallForce> out;
  for (std::size_t c = 0; c < m.wc.size(); ++c)
    if (m.wc.wall[c] == wall && m.wc.ncontacts[c] > 0)
      out.push_back({m.wc.particle[c], -detail::load3(m.wc.f, c)});
  return out;
}
Vec3 Simulation::wall_origin(std::size_t wall) const { return impl_->walls.at(wall).origin; }
Vec3 Simulation::wall_point_to_world(std::size_t wall, const Vec3& b) const {
  const detail::WallState& w = impl_->walls.at(wall);
  return w.origin + detail::mul(w.rot, b);
}
std::size_t Simulation::wall_count() const { return impl_->walls.size(); }

BondCounts Simulation::bonds() const {
  BondCounts c;
  c.installed = impl_->bonds.size();
  for (const Bond& b : impl_->bonds) {
    if (b.state == 3) ++c.intact;
    if (b.state == 1) ++c.broken_tension;
    if (b.state == 2) ++c.broken_shear;
  }
  return c;
}

namespace detail {

void Impl::step_once() {
  if (need_rebuild)
    rebuild();
  else if (need_wall_refresh)
    refresh_wall_candidates();
  split_work();
  pair_forces();
  wall_forces();
  integrate();
  update_walls();
  time += dt;
  ++stats.steps;
  double dw = 0;
  for (const WallState& w : walls) {
    const double rot = std::abs(w.angle - w.angle_ref);
    dw = std::max(dw, norm(w.origin - w.origin_ref) + (rot > 0 ? rot * w.extent : 0.0));
  }
  // The pair list depends on the particles alone; a wall that has moved (a travelling, spinning
  // disc: every ~17 steps at the coarse fidelity) needs only its own candidates looked up again.
  if (2 * max_disp_ > skin_)
    need_rebuild = true;
  else if (dw > 0.5 * skin_)
    need_wall_refresh = true;
}

}  // namespace detail
}  // namespace furrow::dem
