#!/usr/bin/env python3
"""Transcribes the probe's RESULT/WEDGE lines of blade runs (one file per run, r<rake>_d<depth>.txt in the
directory given) into rows of docs/reproduction/direct/blade.csv on stdout (no header: append them). The
conditions the probe does not print are arguments: blade_collect.py DIR FIDELITY_LABEL MODEL_VERSION
[gravity_g width_m soil blade]. The rake x depth grid of 16 December: DIR = the runs of
  furrow-scenario-probe fid coarse binl 0.45 bedd 0.15 binh 0.25 d D v 0.5 G 10 rake R seed 1 threads 1
labelled coarse-bin-0.4x0.45-bed0.15-10mm, model furrow-0.2.0."""
import csv, os, re, sys

D, label, version = sys.argv[1], sys.argv[2], sys.argv[3]
g = sys.argv[4] if len(sys.argv) > 4 else "10"
width = sys.argv[5] if len(sys.argv) > 5 else "0.06"
soil = sys.argv[6] if len(sys.argv) > 6 else "sandy_loam unbonded"
blade = sys.argv[7] if len(sys.argv) > 7 else "sharp prism"
w = csv.writer(sys.stdout, lineterminator="\n")
num = r"(-?[\d.]+(?:e[-+]?\d+)?)"
for f in sorted(os.listdir(D), key=lambda n: [float(x) for x in re.findall(r"[\d.]+(?=_|\.txt)", n)]):
    t = open(os.path.join(D, f)).read()
    m = re.search(r"RESULT tool=blade dp=\S+ d=" + num + " v=" + num + " rake=" + num +
                  r" .*\| draft " + num + " se " + num + " vert " + num +
                  r" \|.*\| sf [\d.]+ n (\d+) steps (\d+) dt \S+ bed [\d.]+s run ([\d.]+)s", t)
    wd = re.search(r"WEDGE phi21\S* " + num + " " + num + r" phi28\S* " + num + " " + num +
                   r" phi35\S* " + num + " " + num, t)
    if not m or not wd:
        print(f"# {f}: no RESULT/WEDGE line (not finished?)", file=sys.stderr)
        continue
    d, v, rake, draft, se, vert, n, steps, run_s = m.groups()
    w21, _, w28, w28v, w35, _ = wd.groups()
    w.writerow([f"{float(rake):g}", d, width, v, g, soil, label, 1, n, draft, se, vert, w21, w28, w35,
                w28v, steps, run_s, blade, version])
