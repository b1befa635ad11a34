# Study: the four hoe openers at 38 mm and 2.22 m/s in the clay calibrated by the study's own
# method with the vane in the study's order (preset clay_study_calibrated: E* = 1.6e7 Pa on every
# contact, Table 1's bonds; docs/scenarios.md "Soils"), at the test fidelity. Against the study's
# PFC hoe table and the field throw. Not run yet: its bed (E* = 1.6e7 Pa) is new and slow to pour
# (a first try on 2026-12-24, beside a paper run, showed 1 % after 15 min; give it a quiet machine).
spec_version: 1
name: repro-hoe-openers-study-calibrated
kind: STUDY_KIND_COMPARISON
soil: {preset: clay_study_calibrated}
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
