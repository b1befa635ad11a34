# The gang study's 5 deg point at the paper fidelity in sandy_loam_pfc's soil (Table 1, pb_rmul 0.7):
# the study's lateral force changes sign between gang 0 and 5 deg (-6.43 N at 0); with the gang
# ends and the shared point of disc-paper-bond-radius-0.7-*.yaml it shows where this soil's does.
# Rows go to direct/paper-service.csv.
spec_version: 1
name: repro-disc-paper-bond-radius-0.7-gang-5
kind: STUDY_KIND_SWEEP
# The soil is sandy_loam_pfc's, spelled out (the paper server that ran it predates the preset).
soil: {preset: sandy_loam, bond_radius_multiplier: 0.7}
tools: [{disc: {}}]
model: {sleeping_soil: true, timestep_safety_factor: 0.8}
grid:
  base: {tilt_angle_deg: 0, depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [5]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
