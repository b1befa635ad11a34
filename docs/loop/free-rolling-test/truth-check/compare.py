#!/usr/bin/env python3
"""The truth check of docs/loop.md ("with two speed rows"): the data (the disc on its 0.3 N m
bearing, beds 101 - 104) against the model at the truth (0.3 N m on the loop's beds 1 - 4), the
loop's fitted value (its final runs, 0.62 N m) and the baseline (imposed spin), all from
runs.csv (every run at the test fidelity, model furrow-0.4.0, exported from the store).

Per row and output the residual (data mean - model mean over four beds) over a pooled sigma:
sqrt((sd_data^2 + sd_baseline^2) / 2 x (1/4 + 1/4)), the same sigma for every model so the
chi-squares compare. Also the bearing's effect on the draft paired bed by bed, on the data's beds
(data - baseline_on_data_beds) and on the loop's (model_at_truth - baseline). Standard library
only: python3 compare.py."""
import csv
import math
import os
from collections import defaultdict
from statistics import mean, variance

OUTPUTS = ("draft_n", "vertical_n", "lateral_n")
runs = defaultdict(dict)  # (set, point) -> seed -> outputs
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "runs.csv")) as f:
    for r in csv.DictReader(f):
        point = (float(r["gang_deg"]), float(r["depth_m"]), float(r["speed_m_s"]))
        runs[(r["set"], point)][int(r["seed"])] = [float(r[o]) for o in OUTPUTS]
points = sorted({p for (_, p) in runs})


def column(s, p, k):
    return [v[k] for v in runs[(s, p)].values()]


for model in ("baseline", "model_at_truth", "model_at_fit"):
    per_output = [0.0, 0.0, 0.0]
    for p in points:
        for k in range(3):
            d, m, b = column("data", p, k), column(model, p, k), column("baseline", p, k)
            sigma = math.sqrt((variance(d) + variance(b)) / 2 * (1 / len(d) + 1 / len(m)))
            per_output[k] += ((mean(d) - mean(m)) / sigma) ** 2
    print(f"{model:15s} chi2 {sum(per_output):6.1f} on {3 * len(points)} "
          f"(draft {per_output[0]:.1f}, vertical {per_output[1]:.1f}, lateral {per_output[2]:.1f})")


def paired_effect(on, off):
    return mean(mean(runs[(on, p)][s][0] - runs[(off, p)][s][0] for s in runs[(off, p)])
                for p in points)


print(f"the bearing's draft effect, paired, mean over {len(points)} rows: data beds "
      f"{paired_effect('data', 'baseline_on_data_beds'):.2f} N, loop beds "
      f"{paired_effect('model_at_truth', 'baseline'):.2f} N")
