# Study: effects of working depth, 12.5 to 75 mm in 12.5 mm steps at 10 deg gang, 2.22 m/s.
# 75 mm is left out: the reproduction runs this study at the test fidelity, whose bed is 70 mm deep,
# and the server refuses a study with a point below its bed (model 0.4.0's submit checks); the
# deep-bed study (disc-depth-deep-bed.yaml, 100 mm) has 62.5 and 75 mm.
spec_version: 1
name: repro-disc-depth
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam}
tools: [{disc: {}}]
grid:
  base: {gang_angle_deg: 10, tilt_angle_deg: 0, speed_m_s: 2.22}
  depth_m: [0.0125, 0.025, 0.0375, 0.05, 0.0625]
fidelity: FIDELITY_COARSE
seed: 1
measure:
  history_every_n_steps: 10
