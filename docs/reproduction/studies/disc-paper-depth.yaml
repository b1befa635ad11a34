# The depth study's 12.5 and 75 mm (gang 10 deg, tilt 0, 2.22 m/s) at the `paper` fidelity:
# 5 mm spheres in the study's own bin and 0.1 m bed, the grain size of the study's PFC model,
# beside the shared point (disc-paper.yaml) and the gang study's ends (disc-paper-gang.yaml).
# Sleeping soil on (docs/models.md, "Sleeping soil": within 2 % of the awake run at this
# fidelity); ~18 min a point on two threads, model 0.3.0. Rendered with the other paper rows
# (direct/paper-service.csv).
spec_version: 1
name: repro-disc-paper-depth
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam}
tools: [{disc: {}}]
model: {sleeping_soil: true}
grid:
  base: {gang_angle_deg: 10, tilt_angle_deg: 0, speed_m_s: 2.22}
  depth_m: [0.0125, 0.075]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
