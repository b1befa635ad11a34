# The depth study's ends at the paper fidelity with the bond radius multiplier 0.7 (an input the
# study does not state; the loop's leading candidate), on the preset's bed. PFC's draft grows
# with the depth as d^2.15; the preset's as d^1.66, the study's packing without bonds as d^1.82.
# Rows go to direct/paper-service.csv.
spec_version: 1
name: repro-disc-paper-bond-radius-0.7-depth
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam, bond_radius_multiplier: 0.7}
tools: [{disc: {}}]
model: {sleeping_soil: true, timestep_safety_factor: 0.8}
grid:
  base: {gang_angle_deg: 10, tilt_angle_deg: 0, speed_m_s: 2.22}
  depth_m: [0.0125, 0.075]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
