# Study section 5.1: disc tilt study, 0/10/20 deg tilt at 10 deg gang, 37.5 mm, 2.22 m/s.
spec_version: 1
name: repro-disc-tilt
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam}
tools: [{disc: {}}]
grid:
  base: {gang_angle_deg: 10, depth_m: 0.0375, speed_m_s: 2.22}
  tilt_angle_deg: [0, 10, 20]
fidelity: FIDELITY_COARSE
seed: 1
measure:
  history_every_n_steps: 10
