# The loop of loop-screen-mini.yaml with its explained verdict confirmed at the coarse fidelity
# (docs/loop.md, "Confirmation at a finer fidelity"): the same 10 mm grains in a bin 0.6 m long
# with a 0.1 m bed (the test bin is 0.3 m long, its bed 0.07 m), the bin's width the study's
# 0.28 m at both. On the store that ran loop-screen-mini.yaml every earlier run is reused, and
# only the confirmation's 2 x 6 coarse runs are simulated.
# `loop.dataset_id` is the id `furrow dataset add free_rolling_test.csv` printed on the store the
# loop ran on; on another store, add the dataset and put its id here.
spec_version: 1
name: loop-free-rolling-test-confirm-coarse
kind: STUDY_KIND_LOOP
soil: {preset: sandy_loam_pfc, bin_width_m: 0.28}
fidelity: FIDELITY_TEST
seed: 1
loop:
  dataset_id: ds-1bea5f484319
  replicate_seeds: 4
  sensitivity_beds: 2
  design: sequential
  screen_fidelity: mini
  confirm_fidelity: coarse
