# Analytic check (PHYSICS.md section 10): a flat 100 mm blade at rake 30..90 deg and depth
# 25..100 mm in the sandy loam, against the McKyes / Godwin-Spoor wedge model.
spec_version: 1
name: repro-blade
kind: STUDY_KIND_COMPARISON
# The 100 mm cut needs a bed deeper than the coarse fidelity's 0.1 m (a tool must stay inside its
# bed: refused at submit otherwise): the direct runner's 0.15 m bed in a 0.45 m bin, 0.25 m high
# (docs/reproduction/direct/README.md, the blade's depth rows).
soil: {preset: sandy_loam, bed_depth_m: 0.15, bin_length_m: 0.45, bin_height_m: 0.25}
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
