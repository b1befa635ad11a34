#!/usr/bin/env python3
"""Transcribes the probe's RESULT/THROW lines of hoe runs (one file per opener, <opener>.txt in the
directory given) into docs/reproduction/direct/hoe.csv on stdout (with its header). The conditions the
probe does not print are arguments: hoe_collect.py DIR FIDELITY SOIL_LABEL MODEL_VERSION SEED
[--no-header]. The run of 16 December:
  furrow-scenario-probe tool hoe preset OPENER soil clay fid test d 0.038 v 2.22 bondx 9.2 seed 1 threads 1
with SOIL_LABEL "clay, bonds x9.2 (vane-calibrated)", model furrow-0.2.0, seeds 1 and 2 (one directory each)."""
import csv, os, re, sys

D, fidelity, soil, version, seed = sys.argv[1:6]
openers = ["single_shoot_spread", "double_shoot_side_band", "double_shoot_paired_row", "triple_shoot"]
num = r"(-?[\d.]+(?:e[-+]?\d+)?)"
cols = ["opener", "soil", "depth_m", "speed_m_s", "fidelity", "seed", "particles", "bonds",
        "bonds_broken_tension", "bonds_broken_shear", "draft_n", "draft_se_n", "vertical_n",
        "lateral_n", "throw_total_m", "throw_left_m", "throw_right_m", "throw_height_m", "steps",
        "dt_s", "bed_s", "run_s", "bed_hash", "model_version"]
w = csv.writer(sys.stdout, lineterminator="\n")
if "--no-header" not in sys.argv:
    w.writerow(cols)
for o in openers:
    p = os.path.join(D, o + ".txt")
    if not os.path.exists(p):
        continue
    t = open(p).read()
    m = re.search(r"RESULT tool=hoe dp=\S+ d=" + num + " v=" + num + r" .*\| draft " + num + " se " + num +
                  " vert " + num + r" \|.*\| sf [\d.]+ n (\d+) steps (\d+) dt (\S+) bed ([\d.]+)s run ([\d.]+)s"
                  r"(?: bed_hash (\w+))?", t)
    th = re.search(r"THROW total " + num + " height " + num + " left " + num + " right " + num + " lat " + num +
                   r" bonds (\d+) broken (\d+)/(\d+)", t)
    if not m or not th:
        print(f"# {o}: no RESULT/THROW line (not finished?)", file=sys.stderr)
        continue
    d, v, draft, se, vert, n, steps, dt, bed_s, run_s, h = m.groups()
    total, height, left, right, lat, bonds, bt, bs = th.groups()
    w.writerow([o, soil, d, v, fidelity, seed, n, bonds, bt, bs, draft, se, vert, lat, total, left, right,
                height, steps, dt, bed_s, run_s, h or "", version])
