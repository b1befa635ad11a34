#!/usr/bin/env python3
"""Transcribes the probe's VANE/THROW/RESULT lines of the vane in the study's order (the packing made
and the vane inserted soft, then the modulus assigned to every contact; probe key vinsE) into CSV on
stdout: docs/reproduction/direct/vane-order.csv (README.md there). Files in the directory given are
named <fidelity>_s<seed>_E<modulus>.txt; the model version is the second argument."""
import csv, os, re, sys

D = sys.argv[1] if len(sys.argv) > 1 else "."
version = sys.argv[2] if len(sys.argv) > 2 else ""
INSERTION_MODULUS = "2.55e6"  # the files' vinsE and settleE: Table 2's kn = 1e4 N/m at 5 mm
cols = ["fidelity", "seed", "modulus_pa", "insertion_modulus_pa", "rpm", "rotation_deg", "insertion_m_s",
        "particles", "bonds", "bonds_broken_tension", "bonds_broken_shear", "study_reading_peak_nm",
        "study_reading_normal_peak_nm", "study_reading_insertion_end_nm", "peak_torque_nm",
        "residual_torque_nm", "steps", "dt_s", "run_s", "bed_hash", "model_version"]
rows = []
for f in os.listdir(D):
    m = re.fullmatch(r"(\w+)_s(\d+)_E([\d.e+-]+)\.txt", f)
    if not m:
        continue
    fid, seed, e = m.groups()
    t = open(os.path.join(D, f)).read()
    v = re.search(r"VANE study_reading_peak_nm ([-\d.]+) study_reading_normal_peak_nm ([-\d.]+) "
                  r"study_reading_insertion_end_nm ([-\d.]+)", t)
    r = re.search(r"RESULT .*torque [-\d.]+ se [-\d.]+ peak ([-\d.]+) residual ([-\d.]+) \| sf [\d.]+ "
                  r"n (\d+) steps (\d+) dt ([\d.e+-]+) bed [\d.]+s run ([\d.]+)s bed_hash (\w+)", t)
    b = re.search(r"bonds (\d+) broken (\d+)/(\d+)", t)
    if not (v and r and b):
        continue
    peak, resid, n, steps, dt, run_s, h = r.groups()
    rows.append([fid, seed, e, INSERTION_MODULUS, 6, 5, 0.25, n, b.group(1), b.group(2), b.group(3),
                 v.group(1), v.group(2), v.group(3), peak, resid, steps, dt, run_s, h, version])
rows.sort(key=lambda r: (r[0], int(r[1]), float(r[2])))
w = csv.writer(sys.stdout, lineterminator="\n")
w.writerow(cols)
w.writerows(rows)
