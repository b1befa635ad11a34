# The truth check (docs/loop.md, "with two speed rows"): the imposed-spin baseline on a data bed (101 - 104), so the bearing's effect on the data's own beds is a paired difference.
spec_version: 1
name: check-free-rolling-imposed-speed-103
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam_pfc, bin_width_m: 0.28}
tools: [{disc: {}}]
grid:
  base: {gang_angle_deg: 0, tilt_angle_deg: 0, depth_m: 0.05, speed_m_s: 2.22}
  speed_m_s: [1.11, 3.33]
fidelity: FIDELITY_TEST
seed: 103
