# Study: the virtual vane shear test in the study's order (docs/scenarios.md "Vane"): the can's
# packing made and the vane inserted with Table 2's kn = 1e4 N/m (2.55e6 Pa at 5 mm), then each of
# the 15 moduli (2e5 .. 1e8 Pa, log-spaced) assigned to every contact and the vane turned at once
# (6 rpm through 5 deg: the forces peak at the start). Through the service, the same runs as the
# direct ones in docs/reproduction/direct/vane-order.csv. Not run yet (2026-12-24): ~10 s a run.
spec_version: 1
name: repro-vane-calibration-study-order
kind: STUDY_KIND_CALIBRATION
soil: {preset: clay}
tools: [{vane: {insertion_modulus_pa: 2.55e6, rotation_rpm: 6, rotation_deg: 5}}]
grid:
  base: {depth_m: 0.05, speed_m_s: 0.25}
calibration:
  target_torque_nm: 2.14
  effective_modulus_pa: [2.0e5, 3.12e5, 4.86e5, 7.57e5, 1.18e6, 1.84e6, 2.87e6, 4.47e6, 6.97e6, 1.09e7, 1.69e7, 2.64e7, 4.12e7, 6.42e7, 1.0e8]
fidelity: FIDELITY_TEST
seed: 1
measure:
  history_every_n_steps: 10
