#pragma once
// The engine's one entry point: particles, bonds and walls of one scene, stepped in time.
// Deterministic: the same inputs give bit-identical results for any OpenMP thread count.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "furrow/dem/params.h"
#include "furrow/dem/vec3.h"
#include "furrow/dem/wall.h"

namespace furrow::dem {

struct EnergyReport {         // J
  double kinetic = 0;         // translational + rotational
  double gravitational = 0;   // m g . x relative to z = 0
  double contact_strain = 0;  // linear springs (normal + shear)
  double bond_strain = 0;     // parallel bonds (force and moment parts)
  double dissipated_friction = 0;
  double dissipated_dashpots = 0;
  double dissipated_local_damping = 0;
  double work_by_walls = 0;  // done on the particles by moving walls
};

struct BondCounts {
  std::size_t installed = 0;
  std::size_t intact = 0;
  std::size_t broken_tension = 0;
  std::size_t broken_shear = 0;
};

struct StepStats {
  double timestep = 0;           // s, as used
  double critical_timestep = 0;  // s, before the safety factor (with a fixed step: at the first
                                 // neighbour build and at bond installation)
  std::size_t contacts = 0;      // active ball-ball contacts (overlapping or bonded)
  std::size_t wall_contacts = 0;
  std::size_t neighbour_rebuilds = 0;
  // wall candidate lists looked up again for a moving wall alone (the pair list kept)
  std::size_t wall_refreshes = 0;
  std::size_t steps = 0;
  std::size_t asleep = 0;              // balls asleep after the last step (ModelParams::sleep)
  std::uint64_t asleep_ball_steps = 0;  // summed over the steps: the integration work saved
};

class Simulation {
 public:
  explicit Simulation(const ModelParams& params);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // --- scene ---------------------------------------------------------------------------
  std::size_t add_particle(const Vec3& position, double radius, double density,
                           const Vec3& velocity = {});
  // Removes every particle for which `drop` returns true (trimming a bed); ids are compacted.
  void remove_particles(const std::function<bool(const Vec3& position, double radius)>& drop);
  std::size_t add_wall(std::unique_ptr<Wall> wall, const WallPose& pose, const WallMotion& motion,
                       const LinearContactParams& material);
  void set_wall_motion(std::size_t wall, const WallMotion& motion);
  // A wall's contact law from now on. The linear force is absolute (k times the overlap, PFC's
  // linear model), so the overlaps its contacts have push with the new stiffness at once.
  void set_wall_material(std::size_t wall, const LinearContactParams& material);
  const LinearContactParams& wall_material(std::size_t wall) const;
  // Bonds every ball-ball pair with gap <= max_gap (PFC "contact method bond gap").
  // strength_scale(midpoint) multiplies tensile strength and cohesion of each new bond
  // (1 everywhere by default; the loop's "strength rising with depth" effect).
  std::size_t install_bonds(double max_gap = 0.0,
                            const std::function<double(const Vec3&)>& strength_scale = {});
  void zero_velocities();
  // Added by the engine: set one particle's state (test set-ups, kinematic drivers), and a
  // constant applied force on it (N, added to contact forces and gravity every step).
  void set_velocity(std::size_t i, const Vec3& velocity);
  void set_spin(std::size_t i, const Vec3& spin);
  void set_applied_force(std::size_t i, const Vec3& force);
  void set_params(const ModelParams& params);  // e.g. switch local damping off for the tool run
  const ModelParams& params() const;

  // --- time ----------------------------------------------------------------------------
  // The timestep is the critical step from the stiffest springs (contacts, bonds, rotation,
  // dashpots; docs/models.md) times the safety factor, re-estimated at neighbour rebuilds.
  void step(std::size_t n = 1);
  double time() const;
  double timestep() const;
  const StepStats& stats() const;

  // --- state ---------------------------------------------------------------------------
  std::size_t size() const;
  Vec3 position(std::size_t i) const;
  Vec3 velocity(std::size_t i) const;
  Vec3 spin(std::size_t i) const;
  double radius(std::size_t i) const;
  double mass(std::size_t i) const;
  // Sleeping soil (ModelParams::sleep): whether particle i is asleep (false with sleep off).
  bool asleep(std::size_t i) const;
  // Stable id given at add_particle (survives spatial sorting; compacted by remove_particles).
  std::size_t id(std::size_t i) const;
  // Index of the particle with a given stable id.
  std::size_t index_of(std::size_t id) const;

  WallLoad wall_load(std::size_t wall, const Vec3& reference_point) const;
  // The same load particle by particle: the force each touching particle exerted ON the wall in
  // the last step (N, world frame), in particle order; the forces sum to wall_load's. For
  // readings that split one wall's load (a vane's blades, as the study's per-blade forces).
  struct ParticleWallForce {
    std::size_t particle = 0;  // index, as position(i)
    Vec3 force;
  };
  std::vector<ParticleWallForce> wall_particle_forces(std::size_t wall) const;
  Vec3 wall_origin(std::size_t wall) const;
  // World position of a body-frame point of the wall, now.
  Vec3 wall_point_to_world(std::size_t wall, const Vec3& body_point) const;
  std::size_t wall_count() const;
  EnergyReport energy() const;
  BondCounts bonds() const;
  double mean_mechanical_energy() const;  // (kinetic) per particle, J: the settling criterion

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow::dem
