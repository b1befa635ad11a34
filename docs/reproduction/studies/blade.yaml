# Analytic check (PHYSICS.md section 10): a flat 100 mm blade at rake 30..90 deg and depth
# 25..100 mm in the sandy loam, against the McKyes / Godwin-Spoor wedge model.
spec_version: 1
name: repro-blade
kind: STUDY_KIND_COMPARISON
soil: {preset: sandy_loam}
tools:
  - blade: {width_m: 0.1, rake_deg: 30}
  - blade: {width_m: 0.1, rake_deg: 45}
  - blade: {width_m: 0.1, rake_deg: 60}
  - blade: {width_m: 0.1, rake_deg: 75}
  - blade: {width_m: 0.1, rake_deg: 90}
grid:
  base: {speed_m_s: 2.22}
  depth_m: [0.025, 0.05, 0.075, 0.1]
fidelity: FIDELITY_COARSE
seed: 1
measure:
  history_every_n_steps: 10
