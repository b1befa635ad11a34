# The gang study's ends at the paper fidelity with the bond radius multiplier 0.7 (an input the
# study does not state; the loop's leading candidate, docs/reproduction.md "fitted by the loop"),
# on the preset's bed: with disc-paper-bond-radius-0.7-tilt.yaml and -depth.yaml it gives every
# PFC disc number for this soil at the study's grain size (the soils table under the paper tilt
# table). Rows go to direct/paper-service.csv.
spec_version: 1
name: repro-disc-paper-bond-radius-0.7-gang-ends
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam, bond_radius_multiplier: 0.7}
tools: [{disc: {}}]
model: {sleeping_soil: true, timestep_safety_factor: 0.8}
grid:
  base: {tilt_angle_deg: 0, depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [0, 30]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
