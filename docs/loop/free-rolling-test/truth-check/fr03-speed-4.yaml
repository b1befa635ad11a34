# The truth check (docs/loop.md, "with two speed rows"): the model itself at the data's 0.3 N m bearing on a loop bed (1 - 4), to compare with the data made on beds 101 - 104.
spec_version: 1
name: check-free-rolling-fr03-speed-4
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam_pfc, bin_width_m: 0.28}
tools: [{disc: {free_rolling: true, bearing_friction_torque_nm: 0.3}}]
grid:
  base: {gang_angle_deg: 0, tilt_angle_deg: 0, depth_m: 0.05, speed_m_s: 2.22}
  speed_m_s: [1.11, 3.33]
fidelity: FIDELITY_TEST
seed: 4
