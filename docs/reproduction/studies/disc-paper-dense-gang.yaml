# Issue 15's leading reading at the study's own grain size: the study's dense bed (poured
# frictionless, solid fraction ~0.62, 229,000 balls of 5 mm in its bin; soil.pour_friction 0,
# docs/scenarios.md "Soil beds"), the preset's microproperties assigned after the settling, as the
# study did. The gang study's ends and the shared point; with disc-paper-dense-depth.yaml the
# depth exponent (PFC: draft ~ d^2.15; furrow's loose bonded bed d^1.64 .. 1.71). Sleeping soil and
# safety 0.8: ~45 - 55 min a point on two threads beside other work, the bed 49 min (2026-12-24).
spec_version: 1
name: repro-disc-paper-dense-gang
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam, pour_friction: 0}
tools: [{disc: {}}]
model: {sleeping_soil: true, timestep_safety_factor: 0.8}
grid:
  base: {tilt_angle_deg: 0, depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [0, 10, 30]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
