# Study: virtual vane shear test, 15 particle moduli over 2e5 .. 1e8 Pa (log-spaced), clay;
# the field torque is 2.14 N m (Table 3).
spec_version: 1
name: repro-vane-calibration
kind: STUDY_KIND_CALIBRATION
soil: {preset: clay}
tools: [{vane: {}}]
grid:
  base: {depth_m: 0.05, speed_m_s: 0.25}
calibration:
  target_torque_nm: 2.14
  effective_modulus_pa: [2.0e5, 3.12e5, 4.86e5, 7.57e5, 1.18e6, 1.84e6, 2.87e6, 4.47e6, 6.97e6, 1.09e7, 1.69e7, 2.64e7, 4.12e7, 6.42e7, 1.0e8]
fidelity: FIDELITY_COARSE
seed: 1
measure:
  history_every_n_steps: 10
