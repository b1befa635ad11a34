# Study: effects of gang angle, 0 to 30 deg in 5 deg steps, 37.5 mm, 2.22 m/s, no tilt.
spec_version: 1
name: repro-disc-gang
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam}
tools: [{disc: {}}]
grid:
  base: {tilt_angle_deg: 0, depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [0, 5, 10, 15, 20, 25, 30]
fidelity: FIDELITY_COARSE
seed: 1
measure:
  history_every_n_steps: 10
