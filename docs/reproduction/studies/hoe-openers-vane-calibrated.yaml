# Study: the four hoe openers at 38 mm and 2.22 m/s in the clay with furrow's vane-calibrated
# bonds (preset clay_vane_calibrated: pb_ten = pb_coh = 1.84e5 Pa, docs/scenarios.md "Soils"),
# at the test fidelity. The pictures of each run (the study's figures 31, 32 and 34) are exported
# into docs/reproduction/figures/ by docs/reproduction/run.
spec_version: 1
name: repro-hoe-openers-vane-calibrated
kind: STUDY_KIND_COMPARISON
soil: {preset: clay_vane_calibrated}
tools:
  - hoe: {preset: single_shoot_spread}
  - hoe: {preset: double_shoot_side_band}
  - hoe: {preset: double_shoot_paired_row}
  - hoe: {preset: triple_shoot}
grid:
  base: {depth_m: 0.038, speed_m_s: 2.22}
fidelity: FIDELITY_TEST
seed: 1
measure:
  history_every_n_steps: 10
