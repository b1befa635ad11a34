# The "measured" data of the loop experiment in docs/loop.md "The loop at the test fidelity on a
# free-rolling disc": furrow itself at the test fidelity in the PFC-conformant soil, the disc
# rolling freely on a 0.3 N m bearing (the effect the loop is not told about), on bed 104, one of
# four beds the loop never uses (it runs on seeds 1 - 4). make_dataset.py averages the four.
spec_version: 1
name: loop-free-rolling-test-data-104
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam_pfc, bin_width_m: 0.28}  # 0.24 m cuts the gang-30, 50 mm chord
tools: [{disc: {free_rolling: true, bearing_friction_torque_nm: 0.3}}]
grid:
  base: {gang_angle_deg: 0, tilt_angle_deg: 0, depth_m: 0.025, speed_m_s: 2.22}
  gang_angle_deg: [0, 15, 30]
  depth_m: [0.025, 0.05]
fidelity: FIDELITY_TEST
seed: 104
