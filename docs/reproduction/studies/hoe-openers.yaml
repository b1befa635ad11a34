# Study: the four hoe openers at 38 mm and 2.22 m/s in the calibrated clay.
spec_version: 1
name: repro-hoe-openers
kind: STUDY_KIND_COMPARISON
soil: {preset: clay}
tools:
  - hoe: {preset: single_shoot_spread}
  - hoe: {preset: double_shoot_side_band}
  - hoe: {preset: double_shoot_paired_row}
  - hoe: {preset: triple_shoot}
grid:
  base: {depth_m: 0.038, speed_m_s: 2.22}
fidelity: FIDELITY_COARSE
seed: 1
measure:
  history_every_n_steps: 10
