# The demo study: the study's gang-angle sweep of the disc opener (0 to 30 deg in 5 deg steps,
# 37.5 mm deep, 2.22 m/s, no tilt) in the study's sandy loam, at the coarse "test" fidelity so
# that it finishes in minutes on a laptop. Change `fidelity` to FIDELITY_PAPER for the study's
# 5 mm spheres (hours).
spec_version: 1
name: demo-disc-gang-sweep
kind: STUDY_KIND_SWEEP
soil:
  preset: sandy_loam
tools:
  - disc: {}
grid:
  base:
    tilt_angle_deg: 0
    depth_m: 0.0375
    speed_m_s: 2.22
  gang_angle_deg: [0, 5, 10, 15, 20, 25, 30]
fidelity: FIDELITY_TEST
seed: 1
measure:
  history_every_n_steps: 10
