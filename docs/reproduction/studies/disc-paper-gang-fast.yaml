# The gang sweep's seven points at the `paper` fidelity (5 mm spheres in the study's own bin and
# 0.1 m bed) with the two options that make a paper pass ~11 min on two threads (issue 16:
# sleeping soil and the step's safety factor 0.8; docs/models.md). The 10 deg point is the probe's
# `direct/sleep/paper/sleep_safety0.8_s1_model030.txt`; gang 0 and 30 pair with the awake runs of
# disc-paper-gang.yaml (safety 0.5). Rendered with the other paper rows (direct/paper-service.csv).
spec_version: 1
name: repro-disc-paper-gang-fast
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam}
tools: [{disc: {}}]
model: {sleeping_soil: true, timestep_safety_factor: 0.8}
grid:
  base: {tilt_angle_deg: 0, depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [0, 5, 15, 20, 25, 30]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
