# The study's dense bed (poured frictionless, solid fraction 0.64 at 5 mm; the study's 229,000
# balls give 0.62) with its bonds made smaller, bond radius multiplier 0.35 (an input the study
# does not state): on this bed the bonds at full size double every force
# (disc-paper-dense-gang.yaml) and without bonds the draft is 14 % low at the shared point
# (disc-paper-dense-unbonded.yaml); the draft interpolated as a + b r^2 between the two is PFC's
# 19.10 N near r = 0.35. The shared point only (~35 - 40 min on two threads; not run yet:
# cancelled on 2026-12-24 for the session's time). Rows go to direct/paper-service.csv.
spec_version: 1
name: repro-disc-paper-dense-bond-radius-0.35
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam, pour_friction: 0, bond_radius_multiplier: 0.35}
tools: [{disc: {}}]
model: {sleeping_soil: true, timestep_safety_factor: 0.8}
grid:
  base: {tilt_angle_deg: 0, depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [10]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
