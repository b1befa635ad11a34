#!/usr/bin/env python3
"""Append the paper-fidelity service studies' rows to direct/paper-service.csv from the stores'
export (docs/reproduction/store.json), with the thrown side's edge (throw_right_m, +x: the side
the disc throws to; docs/scenarios.md) and the other side's (throw_left_m) beside the total.
The CSV holds the paper rows of stores that are gone (model 0.2.0), so it stays the paper
sections' source; a study already in it is not appended twice, and `--backfill` fills the two
throw columns of its existing rows from the export where the export has the same run.

Usage: paper_rows.py [--backfill] [STUDY_NAME ...]   (run store_export.py first)"""
import csv
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CSV = os.path.join(HERE, "paper-service.csv")
EXPORT = os.path.join(HERE, "..", "store.json")
COLUMNS = ["study", "run_id", "label", "tool", "gang_angle_deg", "tilt_angle_deg", "depth_m",
           "speed_m_s", "state", "draft_n", "draft_n_se", "vertical_n", "vertical_n_se",
           "lateral_n", "lateral_n_se", "throw_total_m", "fidelity", "seed", "model_version",
           "throw_left_m", "throw_right_m"]


def cell(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def main(argv):
    backfill = "--backfill" in argv
    names = [a for a in argv if a != "--backfill"]
    export = json.load(open(EXPORT))
    runs = {r["run_id"]: r for r in export["runs"]}
    with open(CSV, newline="") as f:
        rows = list(csv.DictReader(f))
    if backfill:
        for r in rows:
            e = runs.get(r["run_id"])
            for k in ("throw_left_m", "throw_right_m"):
                if not r.get(k) and e is not None and e.get(k) is not None:
                    r[k] = cell(e[k])
    have = {r["study"] for r in rows}
    for name in names:
        if name in have:
            print(f"paper_rows: {name} is already in paper-service.csv; not appended again")
            continue
        new = sorted((e for e in export["runs"] if e["study_name"] == name
                      and e["fidelity"] == "paper" and e["state"] == "succeeded"),
                     key=lambda e: e["run_index"])
        if not new:
            sys.exit(f"paper_rows: no succeeded paper-fidelity run of {name!r} in {EXPORT}")
        for e in new:
            rows.append({k: ("" if k == "study" else cell(e.get(k))) for k in COLUMNS} | {"study": name})
        print(f"paper_rows: {name}: {len(new)} rows")
    with open(CSV, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in COLUMNS})


if __name__ == "__main__":
    main(sys.argv[1:])
