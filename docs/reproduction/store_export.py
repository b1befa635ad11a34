#!/usr/bin/env python3
"""Writes the compact form of the reproduction's stored results, the file render.py reads with
--store, so that a fresh clone re-renders docs/reproduction.md without the store (issue 15
item 7).

    docs/reproduction/store_export.py --db STORE [--db STORE2 ...] [--merge docs/reproduction/store.json]
        --out docs/reproduction/store.json

What it keeps: for every reproduction study (a `name:` of docs/reproduction/studies/*.yaml) the
latest finished study at each fidelity it was run at, as the dashboard views give it
(`study_overview`: the study's id, name, kind, fidelity, seed, state and creation time;
`run_results`: every run's summary, metrics and state, failed runs with their error), and each
run's bed preparation time (`summaries.bed_seconds`). Not the force histories, the pictures or
the specs: the store keeps those (`furrow export RUN`).

--merge starts from an earlier export: a study found in the stores replaces the export's study of
the same name and fidelity when it is newer, so a store that re-ran one study updates only that
study's rows. Several stores (e.g. the paper runs in one and the test runs in another) merge the
same way. The file is JSON, one study or run per line, sorted, so that a re-run's diff shows which
numbers moved.
"""
import argparse
import glob
import json
import os
import sqlite3
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# The columns render.py reads; the in-memory store of render.py --store has exactly these.
STUDY_COLUMNS = ("study_id", "name", "kind", "fidelity", "seed", "state", "created_unix_ms")
RUN_COLUMNS = (
    "run_id", "study_id", "study_name", "study_kind", "run_index", "label", "tool", "tool_kind",
    "gang_angle_deg", "tilt_angle_deg", "depth_m", "speed_m_s", "fidelity", "seed", "state",
    "attempts", "error", "model_version", "draft_n", "draft_n_se", "vertical_n", "vertical_n_se",
    "lateral_n", "lateral_n_se", "torque_nm", "throw_left_m", "throw_right_m", "throw_total_m",
    "throw_height_m", "disturbed_area_m2", "peak_torque_nm", "residual_torque_nm", "particles",
    "steps", "timestep_s", "run_seconds", "bed_hash", "bed_seconds")
FINISHED = ("succeeded", "failed")


def reproduction_names():
    names = set()
    for path in glob.glob(os.path.join(HERE, "studies", "*.yaml")):
        with open(path) as f:
            for line in f:
                if line.startswith("name:"):
                    names.add(line.split(":", 1)[1].strip())
                    break
    return names


def read_store(path, names):
    """{(name, fidelity): {"study": row, "runs": [rows]}} for the latest finished study of each."""
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    found = {}
    for s in db.execute("SELECT %s FROM study_overview WHERE state IN (?, ?) "
                        "ORDER BY created_unix_ms" % ", ".join(STUDY_COLUMNS), FINISHED):
        if s["name"] not in names:
            continue
        runs = db.execute(
            "SELECT %s FROM run_results r LEFT JOIN (SELECT run_id AS sid, bed_seconds FROM summaries) m "
            "ON m.sid = r.run_id WHERE r.study_id = ? ORDER BY r.run_index"
            % ", ".join(RUN_COLUMNS), (s["study_id"],)).fetchall()
        # Later rows of the same name and fidelity replace earlier ones (ordered by creation).
        found[(s["name"], s["fidelity"])] = {"study": dict(s), "runs": [dict(r) for r in runs]}
    db.close()
    return found


def read_export(path):
    found = {}
    with open(path) as f:
        data = json.load(f)
    runs_by_study = {}
    for r in data["runs"]:
        runs_by_study.setdefault(r["study_id"], []).append(r)
    for s in data["studies"]:
        found[(s["name"], s["fidelity"])] = {"study": s, "runs": runs_by_study.get(s["study_id"], [])}
    return found


def merge(into, new):
    for key, entry in new.items():
        old = into.get(key)
        if old is None or entry["study"]["created_unix_ms"] >= old["study"]["created_unix_ms"]:
            into[key] = entry


def write_export(found, out):
    studies = sorted((e["study"] for e in found.values()), key=lambda s: (s["name"], s["fidelity"]))
    runs = sorted((r for e in found.values() for r in e["runs"]),
                  key=lambda r: (r["study_name"], r["fidelity"] or "", r["study_id"], r["run_index"]))
    lines = ["{", '"format": "furrow reproduction store export 1",', '"studies": [']
    lines.append(",\n".join(json.dumps(s, sort_keys=True) for s in studies))
    lines += ["],", '"runs": [']
    lines.append(",\n".join(json.dumps(r, sort_keys=True) for r in runs))
    lines += ["]", "}"]
    text = "\n".join(lines) + "\n"
    if out == "-":
        sys.stdout.write(text)
    else:
        with open(out, "w") as f:
            f.write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", action="append", default=[], help="a furrow SQLite store (repeatable)")
    ap.add_argument("--merge", help="an earlier export to update")
    ap.add_argument("--out", required=True, help="the export to write ('-': standard output)")
    args = ap.parse_args()
    if not args.db and not args.merge:
        ap.error("give at least one --db or --merge")
    names = reproduction_names()
    found = read_export(args.merge) if args.merge and os.path.exists(args.merge) else {}
    for path in args.db:
        if not os.path.exists(path):
            ap.error(f"--db {path}: no such store")
        merge(found, read_store(path, names))
    write_export(found, args.out)
    print(f"store_export: {len(found)} studies, "
          f"{sum(len(e['runs']) for e in found.values())} runs -> {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
