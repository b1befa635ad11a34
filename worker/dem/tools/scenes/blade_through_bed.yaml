# A vertical plate (oriented block) pushed at 0.5 m/s through a small bonded bed in an open bin:
# a jittered lattice falls under gravity, is bonded at step 3000 (contacts within 0.1 mm), and
# the plate's draft (-fx of wall_plate.csv) is written every 50 steps. An example of the format,
# not a calibrated soil.
name: blade-through-bed
model:
  ball_ball: {effective_modulus_pa: 5.0e6, stiffness_ratio: 1.5, friction: 0.5,
              normal_damping_ratio: 0.3}
  ball_wall: {effective_modulus_pa: 5.0e6, stiffness_ratio: 1.5, friction: 0.3,
              normal_damping_ratio: 0.3}
  bond: {effective_modulus_pa: 2.0e6, stiffness_ratio: 1.5, radius_multiplier: 0.5,
         tensile_strength_pa: 2.0e4, cohesion_pa: 2.0e4, friction_angle_deg: 30}
  local_damping: 0.1
  gravity: [0, 0, -9.81]
particles:
  density_kg_m3: 2650
  lattice: {lo: [0.04, 0.0, 0.0], hi: [0.2, 0.1, 0.05], radius: 0.004, spacing: 0.009,
            jitter: 0.3, radius_spread: 0.1, seed: 1}
walls:
  - name: bin
    type: box
    lo: [0, 0, 0]
    hi: [0.2, 0.1, 0.2]
    open_top: true
  - name: plate
    type: block
    half_extents: [0.004, 0.03, 0.04]
    pose: {origin: [0.02, 0.05, 0.06]}
    motion: {velocity: [0.5, 0, 0]}
    reference_point: [0.02, 0.05, 0.0]
run:
  time_s: 0.25
  install_bonds: {at_step: 3000, max_gap_m: 1.0e-4}
output:
  directory: blade-through-bed-out
  wall_history_every: 50
  vtk_every: 1000
