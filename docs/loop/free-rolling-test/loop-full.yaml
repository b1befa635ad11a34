# The loop at the test fidelity on data that hold a free-rolling disc (docs/loop.md, "The loop at
# the test fidelity on a free-rolling disc"): the dataset free_rolling_test.csv (furrow itself,
# the disc on a 0.3 N m bearing, beds 101 - 104), the loop on beds 1 - 4 with the disc's imposed
# spin, every registry effect a candidate, the FULL design on two beds (the side-by-side of
# loop.yaml's sequential design; with run reuse its baseline comes from that loop's runs).
# `loop.dataset_id` is the id `furrow dataset add free_rolling_test.csv` printed on the store the
# loop ran on; on another store, add the dataset and put its id here.
spec_version: 1
name: loop-free-rolling-test-full
kind: STUDY_KIND_LOOP
soil: {preset: sandy_loam_pfc, bin_width_m: 0.28}
fidelity: FIDELITY_TEST
seed: 1
loop:
  dataset_id: ds-732cc9b6ebee
  replicate_seeds: 4
  sensitivity_beds: 2
  design: full
