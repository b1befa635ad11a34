# More rows for the free-rolling test (docs/loop.md, "The loop at the test fidelity on a
# free-rolling disc": tool friction came within 4.7 BIC of the free-rolling disc on the six rows
# of data-seed-102.yaml). The disc on its 0.3 N m bearing at gang 0, 50 mm, at half and 1.5 times
# the speed: a bearing's torque does not grow with the speed, the soil's forces (and with them a
# tool friction's share) do, so these rows part the two. Bed 102, as data-seed-102.yaml.
spec_version: 1
name: loop-free-rolling-test-data-speed-102
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam_pfc, bin_width_m: 0.28}  # as data-seed-102.yaml
tools: [{disc: {free_rolling: true, bearing_friction_torque_nm: 0.3}}]
grid:
  base: {gang_angle_deg: 0, tilt_angle_deg: 0, depth_m: 0.05, speed_m_s: 2.22}
  speed_m_s: [1.11, 3.33]
fidelity: FIDELITY_TEST
seed: 102
