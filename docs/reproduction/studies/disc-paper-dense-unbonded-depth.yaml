# The depth study's ends at the paper fidelity on the study's dense packing without bonds (the
# bed of disc-paper-dense-unbonded.yaml). PFC's draft grows with the depth as d^2.15 (1.75 N at
# 12.5 mm, 82.87 N at 75 mm), the signature of a soil whose strength is its friction; furrow's
# loose bonded preset grows as d^1.64 .. 1.71 (disc-paper-depth.yaml). Rows go to
# direct/paper-service.csv.
spec_version: 1
name: repro-disc-paper-dense-unbonded-depth
kind: STUDY_KIND_SWEEP
soil: {preset: sandy_loam, pour_friction: 0, bond_effective_modulus_pa: 0}
tools: [{disc: {}}]
model: {sleeping_soil: true, timestep_safety_factor: 0.8}
grid:
  base: {gang_angle_deg: 10, tilt_angle_deg: 0, speed_m_s: 2.22}
  depth_m: [0.0125, 0.075]
fidelity: FIDELITY_PAPER
seed: 1
measure:
  history_every_n_steps: 10
