# The one point the disc's three studies share (10 deg gang, 0 deg tilt, 37.5 mm, 2.22 m/s) at
# the `paper` fidelity: 5 mm spheres in the study's own bin (0.4 x 0.6 x 0.3 m, bed 0.1 m, about
# 229,000 particles), the only run at the study's grain size (hours on two threads). Rendered as
# an extra row under the tilt, gang and depth tables.
spec_version: 1
name: repro-disc-paper
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam}
tools: [{disc: {}}]
grid:
  base: {tilt_angle_deg: 0, depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [10]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
