#!/usr/bin/env python3
"""Transcribes the probe's THROW/RESULT lines of the vane runs (one file per run, named as below, in the
directory given) into CSV on stdout: docs/reproduction/direct/vane.csv (README.md there)."""
import csv, re, sys, os
D = sys.argv[1] if len(sys.argv) > 1 else "."
cal = ["2e5", "3.12e5", "4.86e5", "7.57e5", "1.18e6", "1.84e6", "2.87e6", "4.47e6", "6.97e6",
       "1.09e7", "1.69e7", "2.64e7", "4.12e7", "6.42e7", "1e8"]
runs = [("calibration", f"r_{e}.txt", e, 6, 30, 0.25, "shared (settled at 1e8 Pa)") for e in cal]
# The bond-strength sweep at the preset's modulus (probe key bondx: tensile strength and cohesion
# times the factor), files bondx<factor>.txt.
bond_factors = ["1", "5", "10", "15", "25", "125"]
runs += [
    ("rate: 2 rpm", "q_2e5_2rpm.txt", "2e5", 2, 30, 0.25, "shared (settled at 1e8 Pa)"),
    ("rate: 2 rpm", "q_6.42e7_2rpm.txt", "6.42e7", 2, 30, 0.25, "shared (settled at 1e8 Pa)"),
    ("insertion only", "ins_2e5.txt", "2e5", 6, 0.3, 0.25, "shared (settled at 1e8 Pa)"),
    ("insertion only", "ins_1e8.txt", "1e8", 6, 0.3, 0.25, "shared (settled at 1e8 Pa)"),
    ("insertion at 0.05 m/s", "q_1.09e7_vins0.05.txt", "1.09e7", 6, 30, 0.05, "shared (settled at 1e8 Pa)"),
    ("insertion at 0.025 m/s", "q_6.42e7_vins0.025.txt", "6.42e7", 6, 20, 0.025, "shared (settled at 1e8 Pa)"),
    ("bed: own packing", "own_2e5.txt", "2e5", 6, 30, 0.25, "own (settled at 2e5 Pa)"),
]
runs = [r + ("1",) for r in runs]
runs += [("bond strength", f"bondx{x}.txt", "5.692e7", 6, 30, 0.25, "shared (settled at 1e8 Pa)", x)
         for x in bond_factors]
cols = ["role", "modulus_pa", "bond_strength_factor", "bed", "fidelity", "seed", "rpm", "rotation_deg", "insertion_m_s",
        "particles", "bonds", "bonds_broken_tension", "bonds_broken_shear", "peak_torque_nm",
        "residual_torque_nm", "mean_torque_nm", "mean_torque_se_nm", "steps", "dt_s", "run_s",
        "bed_hash", "model_version"]
w = csv.writer(sys.stdout, lineterminator="\n")
w.writerow(cols)
for role, f, e, rpm, rot, vins, bed, bondx in runs:
    p = os.path.join(D, f)
    if not os.path.exists(p):
        continue
    t = open(p).read()
    m = re.search(r"RESULT .*torque ([-\d.]+) se ([-\d.]+) peak ([-\d.]+)(?: residual ([-\d.]+))? \| sf [\d.]+ n (\d+) steps (\d+) dt ([\d.e+-]+) bed [\d.]+s run ([\d.]+)s(?: bed_hash (\w+))?", t)
    b = re.search(r"bonds (\d+) broken (\d+)/(\d+)", t)
    if not m or not b:
        continue
    mean, se, peak, resid, n, steps, dt, run_s, h = m.groups()
    w.writerow([role, e, bondx, bed, "test", 1, rpm, rot, vins, n, b.group(1), b.group(2), b.group(3), peak,
                resid or "", mean, se, steps, dt, run_s, h or "", "furrow-0.1.0"])
