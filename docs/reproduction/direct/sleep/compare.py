#!/usr/bin/env python3
"""Sleeping soil against the awake engine on the same beds: for each point, the mean over the
seeds of (asleep - awake) and its standard error, per output. Awake runs: the loop's run cache
(../loop-pfc/runs.tsv, baseline model); asleep runs: on_g<gang>_t<tilt>_s<seed>.txt here, or in
the directory given (compare.py [DIR], e.g. wake10/)."""
import glob, os, re, statistics as st
import sys

here = os.path.dirname(os.path.abspath(__file__))
runs_dir = os.path.join(here, sys.argv[1]) if len(sys.argv) > 1 else here
QUANTITIES = ("draft_n", "vertical_n", "lateral_n", "throw_total_m")
BASELINE_EFFECTS = ["0", "1", "0", "0", "0", "0", "1", "imposed"]  # run_key's effect fields, neutral

awake = {}
for line in open(os.path.join(here, "..", "loop-pfc", "runs.tsv")):
    key, vals = line.rstrip("\n").split("\t")
    k = key.split()  # version fidelity "seed" S tool soil gang tilt depth speed effects...
    if k[10:] != BASELINE_EFFECTS:
        continue
    d = dict(kv.split("=") for kv in vals.split())
    awake[(float(k[6]), float(k[7]), int(k[3]))] = {q: float(d[q]) for q in QUANTITIES}

asleep = {}
for f in glob.glob(os.path.join(runs_dir, "on_g*_t*_s*.txt")):
    m = re.search(r"on_g([\d.]+)_t([\d.]+)_s(\d+)", f)
    t = open(f).read()
    r = re.search(r"draft ([\d.]+) se [\d.]+ vert ([\d.]+)", t)
    if not r:
        continue
    asleep[(float(m[1]), float(m[2]), int(m[3]))] = {
        "draft_n": float(r[1]), "vertical_n": float(r[2]),
        "lateral_n": float(re.search(r" lat (-?[\d.]+)", t)[1]),
        "throw_total_m": float(re.search(r"THROW total ([\d.]+)", t)[1]),
        "asleep": float(re.search(r"asleep ([\d.]+)", t)[1])}

print("| gang | tilt | seeds | " + " | ".join(f"{q}: awake -> asleep (diff +- se)" for q in QUANTITIES)
      + " | ball-steps asleep |")
print("|---|---|---|" + "---|" * len(QUANTITIES) + "---|")
for g, t in sorted({(g, t) for g, t, _ in asleep}):
    seeds = sorted(s for gg, tt, s in asleep if (gg, tt) == (g, t) and (g, t, s) in awake)
    cells = []
    for q in QUANTITIES:
        a = [awake[(g, t, s)][q] for s in seeds]
        b = [asleep[(g, t, s)][q] for s in seeds]
        d = [y - x for x, y in zip(a, b)]
        se = st.stdev(d) / len(d) ** 0.5 if len(d) > 1 else float("nan")
        scale = 1000 if q == "throw_total_m" else 1
        cells.append(f"{scale * st.mean(a):.1f} -> {scale * st.mean(b):.1f} "
                     f"({scale * st.mean(d):+.1f} +- {scale * se:.1f})")
    frac = st.mean(asleep[(g, t, s)]["asleep"] for s in seeds)
    print(f"| {g:g} | {t:g} | {len(seeds)} | " + " | ".join(cells) + f" | {frac:.2f} |")
