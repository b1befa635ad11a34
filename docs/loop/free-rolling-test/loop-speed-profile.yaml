# The two-speed-row loop (loop-speed.yaml) with the fitted parameter's interval from a profile of
# real runs (loop.profile_interval, docs/loop.md "The fitted parameter's interval"): the bearing
# torque the loop fitted, 0.62 N m against the data's 0.3, came with a sigma of 0.06 from a slope
# that is a secant between two noisy evaluations on two beds; here the chi-square is simulated at
# two more values on all four beds. Every run of loop-speed.yaml is reused.
spec_version: 1
name: loop-free-rolling-test-speed-profile
kind: STUDY_KIND_LOOP
soil: {preset: sandy_loam_pfc, bin_width_m: 0.28}
fidelity: FIDELITY_TEST
seed: 1
loop:
  dataset_id: ds-047b40f918e4
  replicate_seeds: 4
  sensitivity_beds: 2
  design: sequential
  screen_fidelity: mini
  profile_interval: true
