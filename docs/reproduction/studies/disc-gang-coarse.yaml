# The gang-angle sweep's three points with PFC values (0, 10, 30 deg) at the `coarse` fidelity:
# 10 mm spheres in the study's own bin (0.4 x 0.6 x 0.3 m, bed 0.1 m, ~28,000 particles), to set
# beside the test fidelity's narrow, short bin. Rendered as extra rows of the gang sweep.
spec_version: 1
name: repro-disc-gang-coarse
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam}
tools: [{disc: {}}]
grid:
  base: {tilt_angle_deg: 0, depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [0, 10, 30]
fidelity: FIDELITY_COARSE
seed: 1
measure:
  history_every_n_steps: 10
