# The gang study's two ends (0 and 30 deg gang, 0 deg tilt, 37.5 mm, 2.22 m/s) at the `paper`
# fidelity: 5 mm spheres in the study's own bin, the grain size of the study's PFC model, beside
# the shared point (disc-paper.yaml). About 40 min a point on two threads (2026-12-22 engine).
# Rendered under the gang table with the paper row.
spec_version: 1
name: repro-disc-paper-gang
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam}
tools: [{disc: {}}]
grid:
  base: {tilt_angle_deg: 0, depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [0, 30]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
