# The gang study's ends and the shared point at the paper fidelity with the bond radius
# multiplier 0.5 (an input the study does not state; the loops at the test fidelity fitted
# 0.44 - 0.51, docs/reproduction.md "fitted by the loop"), on the preset's bed: beside the
# 0.7 studies (disc-paper-bond-radius-0.7-*.yaml) it gives the forces' slope in this input at the
# study's grain size. Rows go to direct/paper-service.csv.
spec_version: 1
name: repro-disc-paper-bond-radius-0.5-gang
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam, bond_radius_multiplier: 0.5}
tools: [{disc: {}}]
model: {sleeping_soil: true, timestep_safety_factor: 0.8}
grid:
  base: {tilt_angle_deg: 0, depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [10, 0, 30]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
