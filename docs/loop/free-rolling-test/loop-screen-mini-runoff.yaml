# (2026-12-25: the same loop again with the runoff, every earlier run reused from the store.)
# The loop of loop.yaml (the test fidelity, data that hold a free-rolling disc on a 0.3 N m
# bearing) with the sequential design's screen at the mini fidelity (docs/loop.md, "The screen at
# a cheaper fidelity"): a baseline there at each design point on each of the four beds, the
# screen's responses carried to the test fidelity by the factors those paired baselines give;
# the contenders' probes, the fit and the verdict at test, on the same beds as loop.yaml's.
# `loop.dataset_id` is the id `furrow dataset add free_rolling_test.csv` printed on the store the
# loop ran on; on another store, add the dataset and put its id here.
spec_version: 1
name: loop-free-rolling-test-screen-mini-runoff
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
