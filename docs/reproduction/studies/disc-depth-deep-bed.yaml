# The depth sweep's deep end on a 100 mm bed (the study's bed depth): at the test fidelity the
# bed is 70 mm deep and refuses 75 mm. 62.5 mm is run on both beds so that the bed depth's own
# effect on the forces is seen next to the 75 mm point. The test bin is too low for a 0.1 m bed's
# pour (0.166 m needed) and too short for the disc's 0.27 m chord at 75 mm plus a steady window,
# so this study sets its own bin: 0.24 x 0.45 x 0.2 m (the test fidelity's width).
spec_version: 1
name: repro-disc-depth-deep-bed
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam, bed_depth_m: 0.1, bin_length_m: 0.45, bin_height_m: 0.2}
tools: [{disc: {}}]
grid:
  base: {gang_angle_deg: 10, tilt_angle_deg: 0, speed_m_s: 2.22}
  depth_m: [0.0625, 0.075]
fidelity: FIDELITY_TEST
seed: 1
measure:
  history_every_n_steps: 10
