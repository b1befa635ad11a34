# The shared point at the paper fidelity on the bond radius 0.7 soil with the disc rolling freely
# on a bearing of 0.3 N m (the spin integrated from the soil's torque: docs/scenarios.md, "Disc")
# instead of the study's imposed 14.6 rad/s: what the study says PFC could not do ("the
# ground-driven phenomenon could not be realized in PFC3D"), and what its soil bin's disc did.
# Beside disc-paper-bond-radius-0.7-tilt.yaml's imposed-spin row (issue 20 item 6). Rows go to
# direct/paper-service.csv.
spec_version: 1
name: repro-disc-paper-bond-radius-0.7-free-rolling
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam, bond_radius_multiplier: 0.7}
tools: [{disc: {free_rolling: true, bearing_friction_torque_nm: 0.3}}]
model: {sleeping_soil: true, timestep_safety_factor: 0.8}
grid:
  base: {gang_angle_deg: 10, depth_m: 0.0375, speed_m_s: 2.22}
  tilt_angle_deg: [0]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
