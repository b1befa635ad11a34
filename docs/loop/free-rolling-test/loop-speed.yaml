# The free-rolling test's loop (loop-screen-mini-runoff.yaml: the sequential design, the screen
# at mini, the runoff) on eight rows instead of six: the dataset free_rolling_speed_test.csv adds
# gang 0, 50 mm at 1.11 and 3.33 m/s (data-speed-seed-10{1..4}.yaml), where a bearing's constant
# torque and a tool friction that scales with the soil's forces part (docs/loop.md, "The loop at
# the test fidelity on a free-rolling disc": on the six rows the runoff left tool friction 4.7
# BIC behind the free-rolling disc, "ambiguous"). Every run of the six-row loops on the same
# store is reused. `loop.dataset_id` is the id `furrow dataset add free_rolling_speed_test.csv`
# printed on the store the loop ran on; on another store, add the dataset and put its id here.
spec_version: 1
name: loop-free-rolling-test-speed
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
