#!/usr/bin/env python3
"""Renders docs/reproduction.md from stored furrow results and the study's numbers.

    docs/reproduction/render.py --db furrow-data/furrow.db > docs/reproduction.md
    docs/reproduction/render.py --db STORE --keep-from docs/reproduction.md > new.md
        (sections this store has no study for keep their earlier text, marked as carried over)
    docs/reproduction/render.py --store docs/reproduction/store.json --keep-from docs/reproduction.md
        (the same from the committed compact export of the stores, store_export.py: what CI
        re-renders byte for byte)
    docs/reproduction/render.py --direct-into docs/reproduction.md > new.md  (direct runs only)

Reads the dashboard view `run_results` (docs/dashboards.md) for the latest succeeded study of
each reproduction name (repro-*), and the study's own numbers from docs/reproduction/study-data/.
Prints nothing it did not read: a missing study is reported as missing, never filled in.
The vane calibration comes from the store when it holds `repro-vane-calibration`, else from the
direct runs in docs/reproduction/direct/vane.csv (`--direct-into` then re-renders it too).
"""
import argparse
import csv
import json
import math
import os
import re
import sqlite3
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "study-data")


def open_store_export(path):
    """The compact export of store_export.py as an in-memory store with the two dashboard views
    render.py reads (`study_overview`, `run_results`) and the runs' bed times (`summaries`), so
    every section renders from it exactly as from the store it was taken from."""
    import store_export
    with open(path) as f:
        data = json.load(f)
    db = sqlite3.connect(":memory:")
    db.row_factory = sqlite3.Row
    for table, columns, rows in (("study_overview", store_export.STUDY_COLUMNS, data["studies"]),
                                 ("run_results", store_export.RUN_COLUMNS, data["runs"])):
        db.execute("CREATE TABLE %s (%s)" % (table, ", ".join(columns)))
        db.executemany("INSERT INTO %s VALUES (%s)" % (table, ", ".join("?" * len(columns))),
                       [tuple(r[c] for c in columns) for r in rows])
    db.execute("CREATE TABLE summaries AS SELECT run_id, bed_seconds FROM run_results")
    return db


def read_csv(name):
    with open(os.path.join(DATA, name), newline="") as f:
        return list(csv.DictReader(f))


def latest_runs(db, study_name):
    row = db.execute(
        "SELECT study_id, fidelity, seed FROM study_overview WHERE name = ? "
        "AND state IN ('succeeded', 'failed') "
        "ORDER BY created_unix_ms DESC LIMIT 1", (study_name,)).fetchone()
    if row is None:
        return None, []
    runs = db.execute(
        "SELECT * FROM run_results WHERE study_id = ? AND state = 'succeeded' ORDER BY run_index",
        (row["study_id"],)).fetchall()
    return row, runs


def failures(db, study):
    """Failed runs are listed with their error, never left out silently."""
    rows = db.execute("SELECT label, error FROM run_results WHERE study_id = ? AND state = 'failed' "
                      "ORDER BY run_index", (study["study_id"],)).fetchall()
    return [f"- not computed: `{r['label']}`: {r['error']}" for r in rows]


def rel(a, b):
    if a is None or b in (None, 0):
        return ""
    # (a - b) / b: for two negative values (the disc's lateral force at 0 deg gang) a larger
    # magnitude in the same direction reads as positive.
    return f"{100.0 * (a - b) / b:+.1f} %"


def num(v, fmt="{:.2f}"):
    return "" if v is None else fmt.format(v)


def provenance(study, runs):
    if not runs:
        return ""
    versions = sorted({r["model_version"] or "?" for r in runs})
    seconds = sum((r["run_seconds"] or 0) for r in runs)
    particles = sorted({r["particles"] for r in runs if r["particles"]})
    return (f"*furrow {', '.join(versions)}; fidelity `{study['fidelity']}`, seed {study['seed']}, "
            f"study `{study['study_id']}`; {len(runs)} runs, {particles[0] if particles else '?'}"
            f"..{particles[-1] if particles else '?'} particles, {seconds:.0f} s of tool-run wall time.*\n")


def pfc_value(rows, study, quantity, **point):
    for r in rows:
        if r["study"] != study or r["quantity"] != quantity:
            continue
        if all(abs(float(r[k]) - v) < 1e-9 for k, v in point.items() if r[k] not in ("", None)
               and ";" not in r[k]):
            return float(r["value"])
    return None


# The disc's shared point (10 deg gang, 0 deg tilt, 37.5 mm, 2.22 m/s) at finer grains in the
# study's own bin (studies/disc-medium.yaml, disc-paper.yaml): extra rows of the three studies.
GRAIN_SIZE_STUDIES = ("repro-disc-medium", "repro-disc-paper")


def section_disc(db, out):
    pfc = read_csv("disc_pfc_model.csv")
    measured = {r["quantity"]: r for r in read_csv("disc_soilbin_measured.csv")}
    m_draft = float(measured["draft_force_mean_over_tilts"]["value"])
    m_vert = float(measured["vertical_force_mean_over_tilts"]["value"])

    out.append("## Disc opener: tilt study (10 deg gang, 37.5 mm, 2.22 m/s)\n")
    study, runs = latest_runs(db, "repro-disc-tilt")
    if not runs:
        out.append("Not run yet (`repro-disc-tilt`).\n")
    else:
        out.append(provenance(study, runs))
        # The grain-size series' runs (tilt 0 at this study's gang, depth and speed, in the
        # study's own bin) as extra rows.
        rows = [(study, r) for r in runs]
        for name in GRAIN_SIZE_STUDIES:
            s2, r2 = latest_runs(db, name)
            if r2:
                out.append(f"`{name}`: " + provenance(s2, r2))
                rows += [(s2, r) for r in r2]
        out.append("| tilt (deg) | fidelity | draft furrow (N) | draft PFC (N) | vs PFC | vertical furrow (N) | vertical PFC (N) | vs PFC | lateral furrow (N) | throw furrow (mm) | particles | wall (s) |")
        out.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for s, r in rows:
            t = r["tilt_angle_deg"]
            v = abs(r["vertical_n"]) if r["vertical_n"] is not None else None
            pd = pfc_value(pfc, 'tilt', 'draft_force', tilt_deg=t)
            pv = pfc_value(pfc, 'tilt', 'vertical_force', tilt_deg=t)
            out.append(f"| {t:.0f} | {s['fidelity']} | {num(r['draft_n'])} ± {num(r['draft_n_se'])} | "
                       f"{num(pd)} | {rel(r['draft_n'], pd)} | {num(v)} | {num(pv)} | {rel(v, pv)} | "
                       f"{num(r['lateral_n'])} | {num(r['throw_total_m'] and 1000 * r['throw_total_m'], '{:.0f}')} | "
                       f"{r['particles']} | {run_seconds(r)} |")
        out.extend([""] + failures(db, study))
        d = [r["draft_n"] for r in runs if r["draft_n"] is not None]
        v = [abs(r["vertical_n"]) for r in runs if r["vertical_n"] is not None]
        if d and v:
            md, mv = sum(d) / len(d), sum(v) / len(v)
            out.append("")
            out.append(f"Validation against the soil bin (means over the three tilts): draft furrow "
                       f"{md:.1f} N vs measured {m_draft:.0f} N ({rel(md, m_draft)}); vertical furrow "
                       f"{mv:.1f} N vs measured {m_vert:.0f} N ({rel(mv, m_vert)}). The study's PFC "
                       f"model gave 17.5 N and 10.4 N (its vertical error was 50.7 %).\n")
        throws = [(r["tilt_angle_deg"], r["throw_total_m"]) for r in runs]
        out.append(f"Trend check (reported, not tuned): {trend(throws, 'tilt', 'the total throw')}; "
                   f"the study reports the throw rising linearly with tilt (its throw distances are "
                   f"only in a figure).\n")

    section_disc_sweep(db, out, pfc, measured, "repro-disc-gang", "gang_angle_deg", "gang angle",
                       "deg", 1.0, "gang_deg", "gang",
                       extra=("repro-disc-gang-coarse",) + GRAIN_SIZE_STUDIES)
    section_disc_sweep(db, out, pfc, measured, "repro-disc-depth", "depth_m", "depth", "mm", 1000.0,
                       "depth_mm", "depth",
                       extra=("repro-disc-depth-deep-bed",) + GRAIN_SIZE_STUDIES)
    section_disc_grain_size(db, out, pfc, m_draft, m_vert)


# Particle diameter per fidelity (worker/scenarios/setup/fidelity.cpp).
FIDELITY_DIAMETER_MM = {"mini": 20, "test": 10, "coarse": 10, "medium": 7.5, "paper": 5}


def pfc_shared_point_verticals(pfc):
    """The study's model ran the shared point three times (its tilt, gang and depth sweeps all
    pass through gang 10, tilt 0, 37.5 mm): its three vertical forces (N), the depth sweep's read
    off its straight line ("the vertical force linearly increased"), and that line's ends."""
    shallow = pfc_value(pfc, 'depth', 'vertical_force', depth_mm=12.5)
    deep = pfc_value(pfc, 'depth', 'vertical_force', depth_mm=75)
    on_line = shallow + (37.5 - 12.5) / (75 - 12.5) * (deep - shallow)
    return ([pfc_value(pfc, 'tilt', 'vertical_force', tilt_deg=0),
             pfc_value(pfc, 'gang', 'vertical_force', gang_deg=10), on_line], shallow, deep)


def pfc_vertical_scatter(pfc):
    """The three vertical forces of the shared point and their spread, as a sentence."""
    three, shallow, deep = pfc_shared_point_verticals(pfc)
    on_line = three[2]
    mean = sum(three) / 3
    sd = math.sqrt(sum((v - mean) ** 2 for v in three) / 2)
    return (f"The depth sweep's vertical force, which \"linearly increased\" from {num(shallow)} N at "
            f"12.5 mm to {num(deep)} N at 75 mm, is {num(on_line)} N at 37.5 mm on that line: the "
            f"study's model gave this point's vertical force as {' / '.join(num(v) for v in three)} N "
            f"in its three sweeps (mean {num(mean)} N, sd {num(sd)} N = {100 * sd / mean:.0f} %), "
            f"and no 25 % band about any one of them holds all three.")


def section_disc_grain_size(db, out, pfc, m_draft, m_vert):
    """The shared point (10 deg gang, 0 deg tilt, 37.5 mm, 2.22 m/s) from every study that ran
    it: the narrow test bin, then the study's own bin at 10, 7.5 and 5 mm grains."""
    out.append("## Disc opener: grain size at the shared point (10 deg gang, 0 deg tilt, 37.5 mm, "
               "2.22 m/s)\n")
    rows = []
    for name in ("repro-disc-gang", "repro-disc-gang-coarse") + GRAIN_SIZE_STUDIES:
        s, runs = latest_runs(db, name)
        for r in runs:
            if (abs(r["gang_angle_deg"] - 10) < 1e-9 and abs(r["tilt_angle_deg"]) < 1e-9
                    and abs(r["depth_m"] - 0.0375) < 1e-9):
                rows.append((name, s, r))
    if not rows:
        out.append("Not run yet.\n")
        return
    pd = pfc_value(pfc, 'tilt', 'draft_force', tilt_deg=0)
    pv_tilt = pfc_value(pfc, 'tilt', 'vertical_force', tilt_deg=0)
    pv_gang = pfc_value(pfc, 'gang', 'vertical_force', gang_deg=10)
    out.append(f"One run per row (seed 1). The study's PFC model (5 mm, its own bin) at this point: "
               f"draft {num(pd)} N and vertical {num(pv_tilt)} N (tilt study) or {num(pv_gang)} N "
               f"(gang sweep; the study's own inconsistency); the soil bin measured {m_draft:.0f} N "
               f"and {m_vert:.0f} N as means over the three tilts. {pfc_vertical_scatter(pfc)}\n")
    out.append("| grains (mm) | fidelity | bin (m) | study | particles | draft furrow (N) | vs PFC | "
               "vertical furrow (N) | vs PFC (tilt / gang) | lateral furrow (N) | throw (mm) | "
               "steps | bed (s) | run (s) | model |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, s, r in rows:
        fid = s["fidelity"]
        v = abs(r["vertical_n"]) if r["vertical_n"] is not None else None
        bin_txt = "0.24 x 0.30" if fid == "test" else "0.4 x 0.6"
        bed_s = db.execute("SELECT bed_seconds FROM summaries WHERE run_id = ?",
                           (r["run_id"],)).fetchone()
        out.append(f"| {FIDELITY_DIAMETER_MM.get(fid, '?')} | {fid} | {bin_txt} | `{name}` | "
                   f"{r['particles']} | {num(r['draft_n'])} ± {num(r['draft_n_se'])} | "
                   f"{rel(r['draft_n'], pd)} | {num(v)} | {rel(v, pv_tilt)} / {rel(v, pv_gang)} | "
                   f"{num(r['lateral_n'])} | "
                   f"{num(r['throw_total_m'] and 1000 * r['throw_total_m'], '{:.0f}')} | "
                   f"{r['steps']} | {num(bed_s and bed_s[0], '{:.0f}')} | {run_seconds(r)} | "
                   f"{r['model_version']} |")
    out.append("\nThe bed's cost (bed s) is paid once per bed and cached; 0 means the run found it "
               "cached. Wall times are on a shared 2-core machine (the paper and medium runs on two "
               "threads, the others on one).\n")


# The bed depth each fidelity gives a travelling tool (worker/scenarios/setup/fidelity.cpp), for
# the table's bed column when the study does not set soil.bed_depth_m.
FIDELITY_BED_MM = {"mini": 100, "test": 70, "coarse": 100, "medium": 100, "paper": 100}


def run_seconds(r):
    return num(r["run_seconds"], "{:.0f}")


def study_bed_depth_mm(name):
    """The bed depth a study's yaml sets (soil.bed_depth_m), or None for the fidelity's own bed."""
    path = os.path.join(HERE, "studies", name.replace("repro-", "", 1) + ".yaml")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        m = re.search(r"bed_depth_m:\s*([0-9.eE+-]+)", f.read())
    return None if m is None else 1000 * float(m.group(1))


def trend(values, label, what):
    """How a sequence moves along the sweep: rising, or where it does not."""
    pairs = [(x, v) for x, v in values if v is not None]
    drops = [f"{a:g} -> {b:g}" for (a, va), (b, vb) in zip(pairs, pairs[1:]) if vb < va]
    if not drops:
        return f"{what} rises monotonically with {label}"
    return f"{what} does not rise monotonically with {label} (falls at {', '.join(drops)})"


def sign_change(values, label, unit):
    pairs = [(x, v) for x, v in values if v is not None]
    flips = [f"between {a:g} and {b:g} {unit}" for (a, va), (b, vb) in zip(pairs, pairs[1:])
             if (va < 0) != (vb < 0)]
    if not flips:
        return f"the lateral force does not change sign across the {label} sweep"
    return f"the lateral force changes sign {', '.join(flips)}"


def section_disc_sweep(db, out, pfc, measured, name, axis, label, unit, scale, key, pfc_study,
                       extra=()):
    """A one-axis disc sweep: furrow's value, the study's PFC value and the relative error per
    force, wall time per run; studies named in `extra` (the same sweep on another bed, e.g. a
    deeper one for points the fidelity's bed cannot reach) are appended as their own rows."""
    out.append(f"## Disc opener: {label} sweep\n")
    study, runs = latest_runs(db, name)
    if not runs:
        out.append(f"Not run yet (`{name}`).\n")
        return
    blocks = [(name, study, runs)]
    for e in extra:
        s2, r2 = latest_runs(db, e)
        if s2 is not None:  # shown even when every run failed: its errors say why
            blocks.append((e, s2, r2))
    for n, s, r in blocks:
        bed = study_bed_depth_mm(n)
        prefix = f"`{n}`" + (f" (bed {bed:g} mm deep)" if bed else "") + ": "
        prov = provenance(s, r) or (f"*fidelity `{s['fidelity']}`, seed {s['seed']}, study "
                                    f"`{s['study_id']}`; no run succeeded.*\n")
        out.append(prefix + prov if len(blocks) > 1 else prov)
    m_draft = float(measured["draft_force_mean_over_tilts"]["value"])
    m_vert = float(measured["vertical_force_mean_over_tilts"]["value"])
    out.append(f"| {label} ({unit}) | fidelity | bed (mm) | draft furrow (N) | draft PFC (N) | vs PFC | "
               f"vertical furrow (N) | vertical PFC (N) | vs PFC | lateral furrow (N) | "
               f"lateral PFC (N) | vs PFC | draft / vertical soil bin (N) | particles | wall (s) |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    series = []
    for n, s, rs in blocks:
        bed = study_bed_depth_mm(n)
        for r in rs:
            x = r[axis] * scale
            pt = {key: x}
            d = r["draft_n"]
            v = abs(r["vertical_n"]) if r["vertical_n"] is not None else None
            lat = r["lateral_n"]
            pd, pv, pl = (pfc_value(pfc, pfc_study, q, **pt)
                          for q in ("draft_force", "vertical_force", "lateral_force"))
            # The soil bin measured the disc only at 10 deg gang, 37.5 mm (means over 0/10/20 deg tilt).
            at_bin = abs(r["gang_angle_deg"] - 10) < 1e-9 and abs(r["depth_m"] - 0.0375) < 1e-9
            bin_txt = f"{m_draft:.0f} / {m_vert:.0f} (tilt mean)" if at_bin else ""
            out.append(f"| {x:g} | {s['fidelity']} | {f'{bed:g}' if bed else FIDELITY_BED_MM.get(s['fidelity'], '?')} | {num(d)} ± {num(r['draft_n_se'])} | "
                       f"{num(pd)} | {rel(d, pd)} | {num(v)} | {num(pv)} | {rel(v, pv)} | "
                       f"{num(lat)} | {num(pl)} | {rel(lat, pl)} | {bin_txt} | {r['particles']} | "
                       f"{run_seconds(r)} |")
            if n == name:
                series.append((x, d, v, lat))
    out.append("")
    for n, s, _ in blocks:
        out.extend(f if n == name else f.replace("- not computed:", f"- not computed (`{n}`):", 1)
                   for f in failures(db, s))
    out.append("")
    checks = [trend([(x, d) for x, d, _, _ in series], label, "draft"),
              trend([(x, v) for x, _, v, _ in series], label, "vertical force"),
              trend([(x, lat) for x, _, _, lat in series], label, "lateral force")]
    if axis == "gang_angle_deg":
        checks.append(sign_change([(x, lat) for x, _, _, lat in series], label, unit))
        study_says = ("the study reports draft rising (9.38 -> 74.67 N, polynomial) and lateral "
                      "rising linearly (-6.43 -> 101.64 N) with gang angle, the lateral force "
                      "changing sign between 0 and 5 deg, and vertical nearly flat (22.38 / 21.25 / "
                      "28.39 N at 0 / 10 / 30 deg)")
    else:
        study_says = ("the study reports all three forces rising with depth (draft 1.75 -> 82.87 N, "
                      "vertical 3.13 -> 57.40 N, lateral 3.84 -> 116.49 N from 12.5 to 75 mm)")
    out.append(f"Trend checks (reported, not tuned; over `{name}`): {'; '.join(checks)}. For "
               f"comparison, {study_says}.\n")


# Finest first: the fidelities a study may be run at (docs/scenarios.md, "Fidelities").
FIDELITY_ORDER = ["paper", "medium", "coarse", "test", "mini"]


def latest_runs_per_fidelity(db, study_name):
    """The latest finished study of that name at each fidelity it was run at, finest first."""
    found = [r["fidelity"] for r in db.execute(
        "SELECT DISTINCT fidelity FROM study_overview WHERE name = ? "
        "AND state IN ('succeeded', 'failed')", (study_name,))]
    found.sort(key=lambda f: FIDELITY_ORDER.index(f) if f in FIDELITY_ORDER else len(FIDELITY_ORDER))
    result = []
    for f in found:
        row = db.execute(
            "SELECT study_id, fidelity, seed FROM study_overview WHERE name = ? AND fidelity = ? "
            "AND state IN ('succeeded', 'failed') ORDER BY created_unix_ms DESC LIMIT 1",
            (study_name, f)).fetchone()
        runs = db.execute("SELECT * FROM run_results WHERE study_id = ? AND state = 'succeeded' "
                          "ORDER BY run_index", (row["study_id"],)).fetchall()
        result.append((row, runs))
    return result


def cost_line(db, runs):
    """What the runs cost: the bed preparation (paid by the first run on a bed, then cached) and
    the tool runs' steps and step, from the stored summaries."""
    beds = [r[0] for r in db.execute(
        "SELECT bed_seconds FROM summaries WHERE run_id IN (%s)" % ",".join("?" * len(runs)),
        [r["run_id"] for r in runs]) if r[0] is not None]
    steps = [r["steps"] for r in runs if r["steps"]]
    dts = [r["timestep_s"] for r in runs if r["timestep_s"]]
    secs = [r["run_seconds"] for r in runs if r["run_seconds"]]
    if not steps:
        return ""
    parts = []
    if beds and max(beds) < 1:
        parts.append("the bed read from the cache by every run (prepared earlier)")
    elif beds:
        parts.append(f"bed preparation or cache read {min(beds):.0f} .. {max(beds):.0f} s per run")
    parts.append(f"tool runs {min(steps)} .. {max(steps)} steps")
    if dts:
        parts.append(f"a step of {min(dts):.3g} .. {max(dts):.3g} s")
    if secs:
        parts.append(f"{min(secs):.0f} .. {max(secs):.0f} s of wall time each")
    return (f"Cost (wall times as recorded by the workers; the machine's load is in "
            f"docs/reproduction/notes.md): {'; '.join(parts)}.\n")


# The hoe studies and their soils: the clay preset (Table 2, bond strength borrowed from Table 1),
# the clay with furrow's vane-calibrated bonds and the clay at the modulus the study's own
# calibration gives (docs/scenarios.md, "Soils").
HOE_STUDIES = [("repro-hoe-openers", "`clay` (Table 2; bonds 2e4 Pa, borrowed from Table 1)"),
               ("repro-hoe-openers-vane-calibrated",
                "`clay_vane_calibrated` (bonds 1.84e5 Pa, furrow's vane calibration)"),
               ("repro-hoe-openers-study-calibrated",
                "`clay_study_calibrated` (E* = 1.6e7 Pa on every contact: the study's own modulus "
                "calibration, the vane in the study's order; Table 1's bonds)")]


def section_hoe(db, out):
    out.append("## Hoe openers at 38 mm and 2.22 m/s (clay)\n")
    any_run = False
    for name, soil in HOE_STUDIES:
        for study, runs in latest_runs_per_fidelity(db, name):
            if runs:
                any_run = True
                section_hoe_fidelity(db, out, study, runs, soil)
                figure_links(out, f"{name}-{study['fidelity']}", runs)
    if not any_run:
        out.append("Not run yet (`repro-hoe-openers`).\n")


# run.html: `furrow export`'s run page (since 2026-12-25); the SVG pictures: earlier exports.
FIGURES = [("run.html", "the run's page: force history and pictures (figs. 31, 32, 34; opens offline)"),
           ("top_view.svg", "top view of disturbed soil (fig. 31)"),
           ("after_section.svg", "furrow section after the pass (fig. 32)"),
           ("running_section.svg", "running section along the tool path (fig. 34)"),
           ("cross_section.svg", "surface profile before / after")]


def figure_links(out, folder, runs):
    """Links to the runs' pictures that docs/reproduction/run exported beside this file
    (figures/FOLDER/LABEL/: run.html, or the SVG pictures of earlier exports), when they are there."""
    base = os.path.join(HERE, "figures", folder)
    if not os.path.isdir(base):
        return
    lines = []
    for r in runs:
        label = re.sub(r"[^A-Za-z0-9_.-]+", "_", r["label"] or "")
        have = [(f, what) for f, what in FIGURES if os.path.exists(os.path.join(base, label, f))]
        if have:
            links = ", ".join(f"[{what}](reproduction/figures/{folder}/{label}/{f})" for f, what in have)
            lines.append(f"- {r['label']} (run `{r['run_id']}`): {links}")
    if lines:
        out.append(f"Pictures of these runs (`furrow export`, drawn from the stored summaries; the "
                   f"caption of each names its run, fidelity, seed and model version):\n")
        out.extend(lines + [""])


def section_hoe_fidelity(db, out, study, runs, soil):
    pfc = read_csv("hoe_pfc_model.csv")
    field = {r["zone"]: r for r in read_csv("hoe_field_measured.csv")}
    out.append(f"### At the `{study['fidelity']}` fidelity, soil {soil}\n")
    out.append(provenance(study, runs))
    out.append(cost_line(db, runs))
    out.append("Throw per side: left = -x, right = +x (docs/scenarios.md); the side band opener's "
               "one wing and the triple shoot's larger wing are on +x. The study gives the draft of "
               "three openers and the lateral force of two only in figures (blank here).\n")
    out.append("| opener | draft furrow (N) | draft PFC (N) | vs PFC | vertical furrow (N) | vertical PFC (N) | vs PFC | lateral furrow (N) | lateral PFC (N) | vs PFC | throw left / right furrow (mm) | throw furrow (mm) | throw PFC (mm) | vs PFC | throw height furrow (mm) | throw height PFC (mm) | vs PFC | particles | wall (s) |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")

    def p(opener, q):
        for r in pfc:
            if r["opener"] == opener and r["quantity"] == q and r["value"]:
                return float(r["value"])
        return None

    def mm(v):
        return None if v is None else 1000 * v

    spread = None
    for r in runs:
        opener = (r["tool"] or "").replace("hoe:", "")
        v = abs(r["vertical_n"]) if r["vertical_n"] is not None else None
        t, h = mm(r["throw_total_m"]), mm(r["throw_height_m"])
        pd, pv, pl = p(opener, "draft_force"), p(opener, "vertical_force"), p(opener, "lateral_force")
        pt, ph = p(opener, "soil_throw_total"), p(opener, "vertical_throw_height")
        out.append(f"| {opener} | {num(r['draft_n'])} ± {num(r['draft_n_se'])} | {num(pd)} | {rel(r['draft_n'], pd)} | "
                   f"{num(v)} ± {num(r['vertical_n_se'])} | {num(pv)} | {rel(v, pv)} | "
                   f"{num(r['lateral_n'])} ± {num(r['lateral_n_se'])} | {num(pl)} | {rel(r['lateral_n'], pl)} | "
                   f"{num(mm(r['throw_left_m']), '{:.0f}')} / {num(mm(r['throw_right_m']), '{:.0f}')} | "
                   f"{num(t, '{:.0f}')} | {num(pt, '{:.0f}')} | {rel(t, pt)} | "
                   f"{num(h, '{:.0f}')} | {num(ph, '{:.0f}')} | {rel(h, ph)} | {r['particles']} | {run_seconds(r)} |")
        if opener == "single_shoot_spread":
            spread = r
    out.extend([""] + failures(db, study))
    if spread is None or spread["throw_total_m"] is None:
        out.append("Field validation: no single shoot spread throw stored.\n")
        return
    t = 1000 * spread["throw_total_m"]
    out.append("")
    out.append(f"Field validation (single shoot spread, the opener of the field test; Table 3, clay, "
               f"{study['fidelity']} fidelity): furrow throw {t:.0f} mm, against each zone of the field test "
               f"(the study validated against the average, 212.4 mm; its PFC model gave {p('single_shoot_spread', 'soil_throw_total'):.1f} mm):")
    out.append("")
    out.append("| field zone | bulk density (kg/m3) | moisture (% d.b.) | vane torque (N m) | throw field (mm) | furrow vs field | study PFC vs field |")
    out.append("|---|---|---|---|---|---|---|")
    pfc_t = p("single_shoot_spread", "soil_throw_total")
    for zone in ("low", "mid", "high", "average"):
        z = field[zone]
        f = float(z["soil_throw_mm"])
        out.append(f"| {zone} | {z['dry_bulk_density_kg_m3']} | {z['moisture_db_pct']} | {z['vane_torque_Nm']} | "
                   f"{f:.1f} | {rel(t, f)} | {rel(pfc_t, f)} |")
    out.append("")


VANE_HEADING = "## Vane shear calibration (clay)"


def linear_fit(xs, ys):
    """Least squares y = slope x + icpt; returns slope, icpt, R^2, the residual SD s, mean x, Sxx."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    slope = sxy / sxx if sxx > 0 else float("nan")
    icpt = my - slope * mx
    ss_res = sum((y - (slope * x + icpt)) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    r2 = 1 - ss_res / ss_tot if ss_tot > 0 else float("nan")
    s = math.sqrt(ss_res / (n - 2)) if n > 2 else float("nan")
    return slope, icpt, r2, s, mx, sxx


def sci(v):
    """2e+05 -> 2e5, 2.64e+07 -> 2.64e7."""
    return f"{v:.3g}".replace("e+0", "e").replace("e+", "e").replace("e-0", "e-")


def bonds_broken(r):
    """A vane row's broken bonds (tension and shear) with their share of those installed."""
    broken = int(r["bonds_broken_tension"]) + int(r["bonds_broken_shear"])
    return f"{broken} ({100.0 * broken / int(r['bonds']):.0f} %) of {r['bonds']}"


def section_vane_direct(out, cal):
    """The calibration run with the scenario runner directly (docs/reproduction/direct/vane.csv)."""
    rows = read_direct("vane.csv")
    if not rows:
        out.append("Not run yet (`repro-vane-calibration` through the service, or "
                   "`docs/reproduction/direct/vane.csv`).\n")
        return
    cal_rows = [r for r in rows if r["role"] == "calibration"]
    bond_rows = [r for r in rows if r["role"] == "bond strength"]
    checks = [r for r in rows if r["role"] not in ("calibration", "bond strength")]
    slope_s, icpt_s = cal["emod_per_torque_slope"], cal["emod_intercept"]
    target = cal["field_torque_mean"]
    versions = sorted({r["model_version"] for r in rows})
    fids = sorted({r["fidelity"] for r in cal_rows})
    seeds = sorted({r["seed"] for r in cal_rows})
    wall = sum(float(r["run_s"]) for r in cal_rows)
    out.append(f"*Scenario runner run directly (`docs/reproduction/direct/README.md`); furrow "
               f"{', '.join(versions)}; fidelity `{', '.join(fids)}` (10 mm spheres in the study's can, "
               f"r 75 mm, bed 100 mm), seed {', '.join(seeds)}; {len(cal_rows)} moduli, "
               f"{wall:.0f} s of tool-run wall time on a shared 2-core machine (load 6-9, 1 thread "
               f"each). Departures from the study (all in `docs/reproduction/notes.md`): 10 mm instead "
               f"of 5 mm spheres; rotation at 6 rpm (not 1 rpm) through 30 deg; one packing for every "
               f"modulus (settled at 1e8 Pa, then each modulus and the bonds assigned and relaxed, as "
               f"the study assigned its microproperties after settling); torque as the exact sum of "
               f"r x F about the axis (the study: the total vane force at the vane centre). Peak = "
               f"maximum over the rotation, residual = mean of its last 20 %, mean = over the whole rotation with its block standard error; the torque rises to a fluctuating plateau, with no yield peak, so the peak is the plateau's highest excursion.*\n")
    out.append("| particle modulus E* (Pa) | peak torque furrow (N m) | residual furrow (N m) | mean furrow (N m) | torque on the study's line (N m) | peak furrow / study | bonds broken (of installed) | particles | steps | wall (s) |")
    out.append("|---|---|---|---|---|---|---|---|---|---|")
    pts = []
    for r in sorted(cal_rows, key=lambda r: float(r["modulus_pa"])):
        e, t = float(r["modulus_pa"]), float(r["peak_torque_nm"])
        line = (e - icpt_s) / slope_s
        out.append(f"| {sci(e)} | {t:.4f} | {num(fnum(r, 'residual_torque_nm'), '{:.4f}')} | "
                   f"{float(r['mean_torque_nm']):.4f} ± {float(r['mean_torque_se_nm']):.4f} | {line:.3f} | "
                   f"{t / line:.2f} | {bonds_broken(r)} | "
                   f"{r['particles']} | {r['steps']} | {float(r['run_s']):.0f} |")
        pts.append((e, t))
    out.append("")
    es, ts = [p[0] for p in pts], [p[1] for p in pts]
    imax = max(range(len(ts)), key=lambda i: ts[i])
    rising = all(b >= a for a, b in zip(ts, ts[1:]))
    out.append(f"Trend (a check, not a target): the study's torque rises linearly with the modulus "
               f"(R^2 = 1.00); furrow's peak torque {'rises monotonically' if rising else 'does not rise monotonically'} "
               f"with it: {ts[0]:.3f} N m at {sci(es[0])} Pa, {ts[-1]:.3f} N m at {sci(es[-1])} Pa, largest "
               f"{ts[imax]:.3f} N m at {sci(es[imax])} Pa.\n")
    if len(pts) >= 3:
        # The study's form: E* = slope T + intercept, least squares of the modulus on the torque.
        b, a, r2, s, mt, stt = linear_fit(ts, es)
        e_t = b * target + a
        se = s * math.sqrt(1 / len(ts) + (target - mt) ** 2 / stt) if stt > 0 else float("nan")
        bt, at, r2t, _, _, _ = linear_fit(es, ts)
        kp, cp, r2p, _, _, _ = linear_fit([math.log(e) for e in es], [math.log(t) for t in ts])
        inside = min(ts) <= target <= max(ts)
        out.append(f"Fit in the study's form (modulus against torque, least squares over the "
                   f"{len(pts)} moduli): E* = {b:.4g} T {a:+.4g} Pa, R^2 = {r2:.3f}; torque against "
                   f"modulus: T = {bt:.4g} E* {at:+.4g} N m, R^2 = {r2t:.3f}; as a power law, "
                   f"T = {math.exp(cp):.3g} (E*/Pa)^{kp:.3f} N m, R^2 = {r2p:.3f} (least squares in logs). ")
        if inside:
            out[-1] += (f"At the field torque {target} N m the study's form gives E* = {sci(e_t)} ± "
                        f"{se:.2g} Pa (1 sigma of the regression's prediction).\n")
        else:
            out[-1] += (f"**No modulus in 2e5-1e8 Pa gives the field torque {target} N m in furrow**: its "
                        f"peak torques span {min(ts):.3f}-{max(ts):.3f} N m, the field torque is "
                        f"{target / max(ts):.1f} times the largest; the line's value at {target} N m "
                        f"({sci(e_t)} Pa) is an extrapolation outside the data and only shows that the "
                        f"study's form does not describe furrow's calibration.\n")
    out.append(f"The study: E* = {slope_s:,.2f} T {icpt_s:+,.2f} Pa (R^2 = 1.00), which gives "
               f"{slope_s * target + icpt_s:.4g} Pa at {target} N m, while the study reports "
               f"{cal['calibrated_emod']:.4g} Pa (5 % apart); furrow's clay preset uses the reported "
               f"{cal['calibrated_emod']:.4g} Pa.\n")
    if checks:
        out.append("Checks of the departures (same bed, seed and fidelity unless stated):\n")
        out.append("| check | E* (Pa) | insertion (m/s) | rpm | rotation (deg) | bed | peak (N m) | residual (N m) | bonds broken (of installed) | wall (s) |")
        out.append("|---|---|---|---|---|---|---|---|---|---|")
        for r in checks:
            broken = int(r["bonds_broken_tension"]) + int(r["bonds_broken_shear"])
            out.append(f"| {r['role']} | {sci(float(r['modulus_pa']))} | {float(r['insertion_m_s']):g} | {float(r['rpm']):g} | "
                       f"{float(r['rotation_deg']):g} | {r['bed']} | {float(r['peak_torque_nm']):.4f} | "
                       f"{num(fnum(r, 'residual_torque_nm'), '{:.4f}')} | {broken} of {r['bonds']} | "
                       f"{float(r['run_s']):.0f} |")
        out.append("")
    if bond_rows:
        section_vane_bond_strength(out, bond_rows, target)


def section_vane_study_order(out, cal):
    """The vane in the study's order (direct/vane-order.csv): inserted soft, then the modulus assigned."""
    rows = read_direct("vane-order.csv")
    if not rows:
        return
    slope_s, icpt_s = cal["emod_per_torque_slope"], cal["emod_intercept"]
    target = cal["field_torque_mean"]
    versions = sorted({r["model_version"] for r in rows})
    e_ins = sci(float(rows[0]["insertion_modulus_pa"]))
    out.append(f"### The study's order: the vane inserted, then the modulus assigned\n")
    out.append(f"*Scenario runner run directly (`docs/reproduction/direct/vane-order.csv`, probe key "
               f"`vinsE`); furrow {', '.join(versions)}. The clay's packing settled and the vane inserted "
               f"(0.25 m/s, to flush) with soft contacts, Table 2's kn = 1e4 N/m read at 5 mm (ball-ball "
               f"E* = {e_ins} Pa, the walls the preset's 1.27e6 Pa), then the calibration's modulus assigned "
               f"to every contact, ball-ball and ball-wall, and the vane turned at once (6 rpm through "
               f"5 deg; the study: 1 rpm, its forces peaked \"at the very beginning\"). One packing per "
               f"fidelity and seed for every modulus. Torque: the study's reading (per blade the size of "
               f"the resultant times half the blade width, summed over the four), its peak over the "
               f"rotation; beside it the exact r x F peak. PFC's linear force is absolute, so the overlaps "
               f"the soft insertion left push with the assigned stiffness (docs/scenarios.md, \"Vane\").*\n")
    groups = {}
    for r in rows:
        groups.setdefault((r["fidelity"], r["seed"]), []).append(r)
    out.append("| fidelity | seed | particle modulus E* (Pa) | study's reading, peak (N m) | on the study's line (N m) | furrow / study | r x F peak (N m) | bonds broken (of installed) | wall (s) |")
    out.append("|---|---|---|---|---|---|---|---|---|")
    for (fid, seed), g in sorted(groups.items()):
        for r in sorted(g, key=lambda r: float(r["modulus_pa"])):
            e, t = float(r["modulus_pa"]), float(r["study_reading_peak_nm"])
            line = (e - icpt_s) / slope_s
            out.append(f"| `{fid}` | {seed} | {sci(e)} | {t:.4f} | {line:.3f} | {t / line:.2f} | "
                       f"{float(r['peak_torque_nm']):.4f} | {bonds_broken(r)} | {float(r['run_s']):.0f} |")
    out.append("")
    fits = []
    for (fid, seed), g in sorted(groups.items()):
        if len(g) < 3:
            continue
        ts = [float(r["study_reading_peak_nm"]) for r in g]
        es = [float(r["modulus_pa"]) for r in g]
        b, a, r2, s_res, mt, stt = linear_fit(ts, es)
        inside = min(ts) <= target <= max(ts)
        e_t = b * target + a
        se = s_res * math.sqrt(1 / len(ts) + (target - mt) ** 2 / stt) if stt > 0 else float("nan")
        kp = linear_fit([math.log(e) for e in es], [math.log(t) for t in ts])[0]
        fits.append((fid, seed, len(g), b, a, r2, kp, e_t, se, inside, min(ts), max(ts)))
    for fid, seed, n, b, a, r2, kp, e_t, se, inside, tmin, tmax in fits:
        txt = (f"`{fid}`, seed {seed}, {n} moduli, in the study's form (modulus against torque): "
               f"E* = {b:,.0f} T {a:+,.0f} Pa, R^2 = {r2:.4f} (power law exponent of T on E* {kp:.3f}); "
               f"slope {b / slope_s:.2f} times the study's {slope_s:,.0f} Pa/(N m). ")
        if inside:
            txt += (f"**Calibrated at the field torque {target} N m: E* = {sci(e_t)} ± {sci(se)} Pa** "
                    f"(1 sigma of the regression's prediction; the study: {sci(cal['calibrated_emod'])} Pa).")
        else:
            txt += (f"The field torque {target} N m is outside this sweep's readings "
                    f"({tmin:.3f} - {tmax:.3f} N m); the line there gives {sci(e_t)} Pa (an extrapolation).")
        out.append(txt + "\n")
    done = [f for f in fits if f[9]]
    if len(done) >= 2:
        es = [f[7] for f in done]
        m = sum(es) / len(es)
        sd = math.sqrt(sum((e - m) ** 2 for e in es) / (len(es) - 1))
        out.append(f"Over the {len(done)} calibrations above (seeds and fidelities): E* = {sci(m)} Pa, "
                   f"standard deviation {sci(sd)} Pa ({100 * sd / m:.0f} %): the preset "
                   f"`clay_study_calibrated` (docs/scenarios.md, \"Soils\").\n")


def section_vane_bond_strength(out, rows, target):
    """The bond-strength sweep at the preset's modulus: what does calibrate furrow's vane torque."""
    rows = sorted(rows, key=lambda r: float(r["bond_strength_factor"]))
    e = sci(float(rows[0]["modulus_pa"]))
    out.append(f"Bond strength instead of modulus (furrow's own calibration lever, not the study's): "
               f"the clay preset (E* = {e} Pa) with the bonds' tensile strength and cohesion "
               f"(2e4 Pa each in Table 2) times a factor; same bed, fidelity, seed, rate and insertion as "
               f"the calibration rows.\n")
    out.append("| strength factor | pb_ten = pb_coh (Pa) | peak (N m) | residual (N m) | mean (N m) | bonds broken (of installed) | wall (s) |")
    out.append("|---|---|---|---|---|---|---|")
    pts = []
    for r in rows:
        x = float(r["bond_strength_factor"])
        t = float(r["peak_torque_nm"])
        out.append(f"| {x:g} | {sci(2e4 * x)} | {t:.4f} | {num(fnum(r, 'residual_torque_nm'), '{:.4f}')} | "
                   f"{float(r['mean_torque_nm']):.4f} ± {float(r['mean_torque_se_nm']):.4f} | "
                   f"{bonds_broken(r)} | {float(r['run_s']):.0f} |")
        pts.append((x, t))
    out.append("")
    xs, ts = [p[0] for p in pts], [p[1] for p in pts]
    if len(pts) >= 2 and all(t > 0 for t in ts):
        k, c, r2, _, _, _ = linear_fit([math.log(x) for x in xs], [math.log(t) for t in ts])
        line = (f"Power law over the {len(pts)} factors: peak T = {math.exp(c):.3g} x^{k:.3f} N m "
                f"(R^2 = {r2:.3f}, least squares in logs). ")
        above = [i for i in range(1, len(pts)) if (ts[i - 1] - target) * (ts[i] - target) <= 0]
        if above:
            i = above[0]
            # Log-log interpolation between the two factors that bracket the field torque.
            f = (math.log(target) - math.log(ts[i - 1])) / (math.log(ts[i]) - math.log(ts[i - 1]))
            xf = math.exp(math.log(xs[i - 1]) + f * (math.log(xs[i]) - math.log(xs[i - 1])))
            line += (f"The field torque {target} N m lies between factors {xs[i - 1]:g} and {xs[i]:g}: "
                     f"interpolated (log-log) x = {xf:.3g}, i.e. pb_ten = pb_coh = {sci(2e4 * xf)} Pa at this "
                     f"fidelity (one seed; its scatter is about a third, see the vane test).\n")
        else:
            line += (f"No factor in {xs[0]:g}-{xs[-1]:g} reaches the field torque {target} N m "
                     f"(peaks {min(ts):.3f}-{max(ts):.3f} N m).\n")
        out.append(line)


def section_vane(db, out):
    out.append(VANE_HEADING + "\n")
    cal = {r["quantity"]: float(r["value"]) for r in read_csv("vane_calibration.csv")}
    study, runs = (None, []) if db is None else latest_runs(db, "repro-vane-calibration")
    if not runs:
        section_vane_direct(out, cal)
    else:
        section_vane_store(out, cal, study, runs)
    section_vane_study_order(out, cal)


def section_vane_store(out, cal, study, runs):
    out.append(provenance(study, runs))
    out.append("| particle modulus E* (Pa) | peak torque furrow (N m) | torque from the study's line (N m) |")
    out.append("|---|---|---|")
    xs, ys = [], []
    for r in runs:
        e = None
        label = r["label"] or ""
        if label.startswith("E*="):
            e = float(label[3:].replace("Pa", ""))
        t = r["peak_torque_nm"]
        study_t = None if e is None else (e - cal["emod_intercept"]) / cal["emod_per_torque_slope"]
        out.append(f"| {e:.3g} | {num(t, '{:.4f}')} | {num(study_t, '{:.3f}')} |")
        if e is not None and t is not None:
            xs.append(t)
            ys.append(e)
    if len(xs) >= 2:
        slope, icpt, r2 = linear_fit(xs, ys)[:3]
        target = cal["field_torque_mean"]
        out.append("")
        out.append(f"Fit (as the study fitted it, modulus against torque): E* = {slope:.4g} T {icpt:+.4g} Pa, "
                   f"R^2 = {r2:.3f}. Modulus for the field torque {target} N m: {slope * target + icpt:.3g} Pa. "
                   f"The study: E* = {cal['emod_per_torque_slope']:.6g} T {cal['emod_intercept']:+.6g} "
                   f"(gives {cal['emod_per_torque_slope'] * target + cal['emod_intercept']:.3g} Pa at 2.14 N m, "
                   f"while it reports {cal['calibrated_emod']:.4g} Pa; this reproduction uses the reported "
                   f"value for the clay preset).\n")


DIRECT = os.path.join(HERE, "direct")


def read_direct(name):
    path = os.path.join(DIRECT, name)
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if not r[next(iter(r))].startswith("#")]


def fnum(r, k):
    v = r.get(k, "")
    return None if v in ("", None) else float(v)

# Screen rows that keep the baseline's packing (the probe pours with the preset's model and relaxes
# under the changed one, Bed::pour_model) are compared with `base_relaxed`, which went through the
# same relaxation unchanged; the others (a new bed, another step, the run undamped) with `base`.
SCREEN_SAME_PACKING_KEYS = {"dpmode", "betabb", "betaw_only", "sratio", "kratio", "bkratio",
                            "brmul", "bmcf", "bdash", "muw_only", "mubb", "Ew", "alpharun", "relax"}
# The gang table: each leading input at the gang study's ends beside the shared point, as
# (label, screen row at gang 10); its rows at gang G are "gang_G" and "gang_G,<row>".
SCREEN_GANG_INPUTS = (("preset", "base"),
                      ("preset, relaxed again (the baseline of the same-packing rows)", "base_relaxed"),
                      ("wall friction 0", "wall_friction_0"),
                      ("bond radius 0.5", "bond_radius_0.5"), ("bond radius 0.7", "bond_radius_0.7"),
                      ("density 1560", "density_1560"),
                      ("run undamped", "run_undamped"), ("disc bevel band only", "disc_band_only"),
                      ("spin reversed (lowest point forwards)", "spin_reversed"),
                      ("no spin", "spin_none"),
                      ("bonded pairs' dashpots kept while apart", "bond_dashpots_apart"),
                      ("disc faceted, 64 facets around", "disc_faceted_64"),
                      ("wall modulus x0.5", "wall_modulus_x0.5"),
                      ("wall modulus x0.2", "wall_modulus_x0.2"),
                      ("wall modulus x0.1", "wall_modulus_x0.1"),
                      ("bond strength x0.5", "bond_strength_x0.5"),
                      ("bond strength x0.3", "bond_strength_x0.3"),
                      ("no bonds", "bonds_none"),
                      ("no bonds, on the study's packing (poured frictionless)",
                       "pour_friction_0,bonds_none"))
SCREEN_QUANTITIES = (("draft_n", "draft_se_n", "draft (N)", 1.0),
                     ("vertical_n", "vertical_se_n", "vertical (N)", 1.0),
                     ("lateral_n", "lateral_se_n", "lateral (N)", 1.0),
                     ("throw_total_m", None, "throw (mm)", 1000.0))


def screen_reference(row):
    keys = row["keys"].split()[::2]
    if any(k in ("pourmu", "rho") for k in keys):
        return "base"
    return "base_relaxed" if set(keys) & SCREEN_SAME_PACKING_KEYS else "base"


def section_screen(out):
    """The study's unstated inputs, one at a time, at the disc's shared point (direct/screen.csv)."""
    rows = read_direct("screen.csv")
    out.append("## The study's unstated inputs, screened (scenario runner, direct)\n")
    if not rows:
        out.append("Not run yet (`docs/reproduction/direct/screen.csv`).\n")
        return
    by = {}
    for r in rows:
        by.setdefault(r["input"], {})[r["seed"]] = r
    seeds = sorted({r["seed"] for r in rows}, key=int)
    fid = sorted({r["fidelity"] for r in rows})
    ver = sorted({r["model_version"] for r in rows})
    pfc = read_csv("disc_pfc_model.csv")
    p_draft = pfc_value(pfc, "tilt", "draft_force", tilt_deg=0, gang_deg=10, depth_mm=37.5)
    p_vert = pfc_value(pfc, "tilt", "vertical_force", tilt_deg=0, gang_deg=10, depth_mm=37.5)
    p_vert_gang = pfc_value(pfc, "gang", "vertical_force", gang_deg=10, depth_mm=37.5)
    # Run-to-run chaos: `base` and `base_relaxed` are the same physics from a bed that differs by a
    # relaxation, so their difference on one bed estimates sqrt(2) sd of one run.
    chaos = {}
    for q, _, _, scale in SCREEN_QUANTITIES:
        d2 = [(scale * (fnum(by["base"][s], q) - fnum(by["base_relaxed"][s], q))) ** 2 / 2
              for s in seeds if s in by.get("base", {}) and s in by.get("base_relaxed", {})]
        chaos[q] = math.sqrt(sum(d2) / len(d2)) if d2 else 0.0
    out.append(f"*Scenario runner run directly (`docs/reproduction/direct/screen_run`, rows transcribed by "
               f"`screen_collect.py`; probe keys in `docs/reproduction/direct/README.md`). The disc at the "
               f"shared point (gang 10 deg, tilt 0, 37.5 mm, 2.22 m/s), fidelity `{', '.join(fid)}`, bed "
               f"seeds {' and '.join(seeds)}, {', '.join(ver)}; one input changed per row from the "
               f"`sandy_loam` preset. The study's PFC model at this point: draft {num(p_draft)} N, "
               f"vertical {num(p_vert)} N (tilt study) or {num(p_vert_gang)} N (gang study). Delta = the "
               f"mean over the seeds of the row minus its reference on the same bed: `base_relaxed` (the "
               f"baseline poured and relaxed the same way) for a change of the contact model, `base` for "
               f"a new bed (density, pour), another step or an undamped run. Sigma combines the runs' "
               f"block-averaged standard errors with the run-to-run chaos, which is far larger: its sd "
               f"for one run is estimated from the two baselines, the same physics on beds that differ "
               f"by one relaxation (draft {chaos['draft_n']:.1f} N, vertical {chaos['vertical_n']:.1f} N, "
               f"lateral {chaos['lateral_n']:.1f} N, throw {chaos['throw_total_m']:.0f} mm). A change "
               f"within about 2 sigma is not resolved at this fidelity.*\n")
    hdr = "| input | probe keys |"
    sep = "|---|---|"
    for _, _, label, _ in SCREEN_QUANTITIES:
        hdr += f" {label}, seeds {' / '.join(seeds)} | delta | delta / sigma |"
        sep += "---|---|---|"
    out.append(hdr)
    out.append(sep)
    for name, per in by.items():
        if name.startswith(("tilt_", "wall_friction_0,tilt", "gang_")):
            continue
        ref = by.get(screen_reference(next(iter(per.values()))), {})
        cells = [name, f"`{next(iter(per.values()))['keys']}`" if next(iter(per.values()))["keys"] else ""]
        for q, qse, _, scale in SCREEN_QUANTITIES:
            vals = [fnum(per[s], q) if s in per else None for s in seeds]
            cells.append(" / ".join(num(None if v is None else v * scale, "{:.1f}") for v in vals))
            deltas, var = [], 0.0
            for s in seeds:
                if s in per and s in ref and per[s] is not ref[s]:
                    deltas.append(scale * (fnum(per[s], q) - fnum(ref[s], q)))
                    var += 2 * chaos[q] ** 2
                    if qse:
                        var += fnum(per[s], qse) ** 2 + fnum(ref[s], qse) ** 2
            if not deltas or name in ("base", "base_relaxed"):
                cells += ["", ""]
                continue
            d = sum(deltas) / len(deltas)
            sigma = math.sqrt(var) / len(deltas)
            cells.append(f"{d:+.1f}")
            cells.append(f"{d / sigma:+.1f}" if sigma > 0 else "")
        out.append("| " + " | ".join(cells) + " |")
    out.append("")
    tilt_rows = [(label, by.get(name, {})) for label, name in (
        ("preset", "tilt_-20"), ("preset", "base"), ("preset", "tilt_+20"),
        ("wall friction 0", "wall_friction_0,tilt_-20"), ("wall friction 0", "wall_friction_0"),
        ("wall friction 0", "wall_friction_0,tilt_+10"), ("wall friction 0", "wall_friction_0,tilt_+20"))
        if by.get(name)]
    if tilt_rows:
        out.append("Tilt, both signs (the study's PFC model: draft 19.1 / 17.3 / 16.2 N and vertical "
                   "13.71 / 8.93 / 8.42 N at 0 / 10 / 20 deg, throw rising). furrow-0.2.0's sign and "
                   "pivot: +20 deg = the face looking down, the lowest point kept at depth (0.4.0's "
                   "-20 deg with `tilt_pivot: lowest_point`; the table after this one has 0.4.0's). "
                   "Means over the seeds run:\n")
        out.append("| soil | tilt (deg) | draft (N) | vertical (N) | lateral (N) | throw (mm) | seeds |")
        out.append("|---|---|---|---|---|---|---|")
        for label, per in tilt_rows:
            rs = list(per.values())
            mean = lambda q: sum(fnum(r, q) for r in rs) / len(rs)
            out.append(f"| {label} | {float(rs[0]['tilt_deg']):+g} | {mean('draft_n'):.1f} | "
                       f"{mean('vertical_n'):.1f} | {mean('lateral_n'):.1f} | "
                       f"{1000 * mean('throw_total_m'):.0f} | {', '.join(sorted(per, key=int))} |")
        out.append("")
    section_tilt_pivot(out)
    section_screen_gang(out, by)
    section_screen_fine(out)


TILT_PIVOT_ROWS = (("base", 0), ("tilt_10,pivot_centre", 10), ("tilt_20,pivot_centre", 20),
                   ("tilt_10,pivot_lowest_point", 10), ("tilt_20,pivot_lowest_point", 20))


def section_tilt_pivot(out):
    """The tilt study under model 0.4.0's sign, about either pivot (direct/tilt-pivot.csv, the
    screen's runs of docs/scenarios.md "Tilt"): means and standard errors over the beds."""
    rows = read_direct("tilt-pivot.csv")
    if not rows:
        return
    pfc = read_csv("disc_pfc_model.csv")
    by = {}
    for r in rows:
        by.setdefault(r["input"], []).append(r)
    versions = sorted({r["model_version"] for r in rows})
    out.append("The tilt study under model 0.4.0's sign (t > 0 = the cutting face looks up), the "
               "disc turned about the centre of its cutting face (the default) or about its lowest "
               "point (docs/scenarios.md, \"Tilt\"; `docs/reproduction/direct/tilt-pivot.csv`, raw "
               f"`direct/tilt-pivot/`; fidelity `{rows[0]['fidelity']}`, {', '.join(versions)}; "
               "mean +- standard error over the beds; change = against the upright disc on the same "
               "beds; PFC: the tilt study, whose throw rose with the tilt. The total throw is the "
               "width of the thrown soil, left + right of the line under the disc's centre; the "
               "thrown side's is the study's reading, the farthest bulk particle's x from that "
               "line):\n")
    out.append("| pivot | tilt (deg) | beds | draft (N) | change | PFC change | vertical (N) | change | "
               "PFC change | lateral (N) | throw, total (mm) | change | throw, thrown side (mm) | "
               "change |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")

    def stats(rs, q, scale=1.0):
        v = [scale * abs(fnum(r, q)) if q == "vertical_n" else scale * fnum(r, q) for r in rs]
        m = sum(v) / len(v)
        se = (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v))
              if len(v) > 1 else float("nan"))
        return m, se

    upright = by.get("base", [])
    for label, tilt in TILT_PIVOT_ROWS:
        rs = by.get(label)
        if not rs:
            continue
        seeds = {r["seed"] for r in rs}
        ref = [r for r in upright if r["seed"] in seeds]
        pivot = "(upright)" if label == "base" else label.split("pivot_")[1]
        cells = [pivot, f"{tilt:g}", ", ".join(sorted(seeds, key=int))]
        for q, pq, scale in (("draft_n", "draft_force", 1), ("vertical_n", "vertical_force", 1),
                             ("lateral_n", None, 1), ("throw_total_m", None, 1000),
                             ("throw_right_m", None, 1000)):
            m, se = stats(rs, q, scale)
            cells.append(f"{m:.1f} ± {se:.1f}")
            if q == "lateral_n":
                continue
            m0 = stats(ref, q, scale)[0] if ref else None
            cells.append("" if label == "base" or not m0 else f"{100 * (m - m0) / m0:+.0f} %")
            if pq:
                p0 = pfc_value(pfc, "tilt", pq, gang_deg=10.0, tilt_deg=0.0, depth_mm=37.5)
                pt = pfc_value(pfc, "tilt", pq, gang_deg=10.0, tilt_deg=float(tilt), depth_mm=37.5)
                cells.append("" if label == "base" else f"{100 * (pt - p0) / p0:+.0f} %")
        out.append("| " + " | ".join(cells) + " |")
    out.append("")


def section_screen_fine(out):
    """Screen rows re-run at finer grains (direct/screen-fine.csv), against the study's PFC."""
    rows = read_direct("screen-fine.csv")
    if not rows:
        return
    pfc = read_csv("disc_pfc_model.csv")

    def ref(study, q, g):
        if study == "tilt":
            return pfc_value(pfc, "tilt", q, tilt_deg=0, gang_deg=g, depth_mm=37.5)
        return pfc_value(pfc, "gang", q, gang_deg=g, depth_mm=37.5)

    out.append("At finer grains (the study's bin; one run each, raw probe output in "
               "`docs/reproduction/direct/screen-<fidelity>/`; the preset at the same fidelity is in "
               "the grain-size table above; PFC: the tilt study at 10 deg gang, the gang study "
               "elsewhere and for the second vertical figure):\n")
    out.append("| input | probe keys | fidelity | gang (deg) | seed | particles | draft (N) | vs PFC | "
               "vertical (N) | vs PFC (tilt / gang) | lateral (N) | throw (mm) | steps | dt (s) | "
               "run (s) | model |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        g = float(r["gang_deg"])
        d, v = fnum(r, "draft_n"), fnum(r, "vertical_n")
        p_draft = ref("tilt", "draft_force", g) or ref("gang", "draft_force", g)
        out.append(f"| {r['input']} | `{r['keys']}` | `{r['fidelity']}` | {g:g} | {r['seed']} | "
                   f"{r['particles']} | {num(d)} ± {num(fnum(r, 'draft_se_n'))} | {rel(d, p_draft)} | "
                   f"{num(v)} | {rel(v, ref('tilt', 'vertical_force', g))} / "
                   f"{rel(v, ref('gang', 'vertical_force', g))} | {num(fnum(r, 'lateral_n'))} | "
                   f"{1000 * fnum(r, 'throw_total_m'):.0f} | {r['steps']} | {r['dt_s']} | "
                   f"{num(fnum(r, 'run_s'), '{:.0f}')} | {r['model_version']} |")
    out.append("")


def section_screen_gang(out, by):
    """The leading inputs at gang 0 / 10 / 30 against the study's gang sweep (PFC)."""
    gangs = (0, 10, 30)

    def rows_at(row, g):
        if g == 10:
            return by.get(row, {})
        return by.get(f"gang_{g}" if row == "base" else f"gang_{g},{row}", {})

    inputs = [(label, row) for label, row in SCREEN_GANG_INPUTS
              if any(rows_at(row, g) for g in (0, 30))]
    if not inputs:
        return
    pfc = read_csv("disc_pfc_model.csv")

    def ref(q, g):
        v = pfc_value(pfc, "gang", q, gang_deg=g, depth_mm=37.5)
        if v is None and g == 10 and q == "draft_force":  # the gang study prints no 10 deg draft
            v = pfc_value(pfc, "tilt", q, tilt_deg=0, gang_deg=10, depth_mm=37.5)
        return v

    out.append("The leading inputs at the gang study's ends (gang 0 / 10 / 30 deg, tilt 0, 37.5 mm; "
               "means over the seeds run). An input that closes the gap at 10 deg by changing the "
               "model's shape should keep the study's shape at 0 and 30 deg too:\n")
    out.append("| input | draft 0 / 10 / 30 (N) | vertical 0 / 10 / 30 (N) | lateral 0 / 10 / 30 (N) | "
               "throw 0 / 10 / 30 (mm) | seeds |")
    out.append("|---|---|---|---|---|---|")
    out.append("| the study's PFC model (gang study; draft at 10 deg: tilt study) | " + " | ".join(
        " / ".join(num(ref(q, g), "{:.1f}") for g in gangs)
        for q in ("draft_force", "vertical_force", "lateral_force")) + " | | |")
    for label, row in inputs:
        cells = []
        for q, scale in (("draft_n", 1), ("vertical_n", 1), ("lateral_n", 1), ("throw_total_m", 1000)):
            vals = []
            for g in gangs:
                rs = list(rows_at(row, g).values())
                vals.append(sum(scale * fnum(r, q) for r in rs) / len(rs) if rs else None)
            cells.append(" / ".join(num(v, "{:.1f}" if scale == 1 else "{:.0f}") for v in vals))
        seeds = sorted({s for g in gangs for s in rows_at(row, g)}, key=int)
        out.append(f"| {label} | " + " | ".join(cells) + f" | {', '.join(seeds)} |")
    out.append("")


LOOP_PFC = os.path.join(DIRECT, "loop-pfc")
# The loops run on the study's PFC tables (one run cache, loop-pfc/runs.tsv; each loop's report
# in its own folder): folder, what it fitted.
LOOP_PFC_RUNS = (
    ("loop-pfc", "every row the test fidelity can run (the tilt study, the gang study, the shared "
                 "point; not the depth study's 12.5 and 75 mm)"),
    ("loop-pfc-gang", "the gang study's rows and the shared point only (gang 0 / 10 / 30 deg): "
                      "the tilt study's 10 and 20 deg left out, whose trend no input tried "
                      "reverses (the tilt table above)"),
    ("loop-pfc-gang2", "the same rows with two inputs allowed (`--max-effects 2`) and the noise "
                       "model of 22 December (pooled in two groups per output: docs/loop.md): "
                       "does the wall friction on top of the bond radius close the rest?"),
    ("loop-pfc-040", "the first loop's rows and candidates again under model 0.4.0, whose tilt "
                     "turns the disc about its centre (docs/scenarios.md, \"Tilt\"): the tilt "
                     "study's trend now has the study's sign"),
)


def loop_versions(folder):
    """The model versions of a loop's runs: its own run cache (folder/runs.tsv) where it has one,
    else the cache the first loops share (loop-pfc/runs.tsv)."""
    own = os.path.join(DIRECT, folder, "runs.tsv")
    cache = own if os.path.exists(own) else os.path.join(LOOP_PFC, "runs.tsv")
    if not os.path.exists(cache):
        return set()
    with open(cache) as f:
        return {line.split(" ", 1)[0] for line in f if line.strip()}


def study_model_options(study):
    """The `model:` line of the committed study file named `study` (docs/reproduction/studies/),
    e.g. "sleeping_soil: true", and its soil's settings beyond the preset (e.g. "soil
    pour_friction: 0"); "preset" when the study sets neither. Flow-style one-liners only, the form
    those files use."""
    folder = os.path.join(HERE, "studies")
    for name in sorted(os.listdir(folder)):
        with open(os.path.join(folder, name)) as f:
            text = f.read()
        if re.search(r"^name:\s*" + re.escape(study) + r"\s*$", text, re.M):
            m = re.search(r"^model:\s*\{(.*)\}\s*$", text, re.M)
            soil = re.search(r"^soil:\s*\{(.*)\}\s*$", text, re.M)
            extra = [kv.strip() for kv in soil.group(1).split(",")] if soil else []
            extra = [kv for kv in extra if kv and not kv.startswith("preset:")]
            parts = ([m.group(1).strip()] if m else []) + (["soil " + ", ".join(extra)] if extra else [])
            return "; ".join(parts) if parts else "preset"
    return "?"


def section_paper_service(out):
    """Service runs at the paper fidelity whose store is not this session's (direct/
    paper-service.csv: `furrow results STUDY --format csv` of each, the study named per row)."""
    rows = [r for r in read_direct("paper-service.csv") if r["study"] not in TILT_CENTRE_STUDIES]
    if not rows:
        return
    pfc = read_csv("disc_pfc_model.csv")
    out.append("The disc's points at the paper fidelity (5 mm grains, the study's bin and bed; "
               "through the service, one run per point; `furrow results STUDY --format csv` "
               "committed as `docs/reproduction/direct/paper-service.csv`; studies in "
               "`docs/reproduction/studies/`). The shared point is the grain-size table's; each row "
               "is compared with the PFC table its point belongs to (a tilt other than 0: the tilt "
               "study's; a depth other than 37.5 mm: the depth study's; else the gang study's):\n")
    out.append("| study | gang (deg) | tilt (deg) | depth (mm) | draft (N) | PFC | vs PFC | vertical (N) | "
               "PFC | vs PFC | lateral (N) | PFC | throw (mm) | fidelity | seed | model | options |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        g, depth_mm = float(r["gang_angle_deg"]), 1000 * float(r["depth_m"])
        tilt = float(r["tilt_angle_deg"])
        point = dict(gang_deg=g, tilt_deg=tilt, depth_mm=round(depth_mm, 1))
        table = "tilt" if tilt != 0 else "depth" if abs(depth_mm - 37.5) > 1e-6 else "gang"
        p = {q: pfc_value(pfc, table, q, **point)
             for q in ("draft_force", "vertical_force", "lateral_force")}
        d, v, lat = fnum(r, "draft_n"), abs(fnum(r, "vertical_n")), fnum(r, "lateral_n")
        out.append(f"| `{r['study']}` | {g:g} | {tilt:g} | {depth_mm:g} | "
                   f"{num(d)} ± {num(fnum(r, 'draft_n_se'))} | {num(p['draft_force'])} | "
                   f"{rel(d, p['draft_force'])} | {num(v)} | {num(p['vertical_force'])} | "
                   f"{rel(v, p['vertical_force'])} | {num(lat)} | {num(p['lateral_force'])} | "
                   f"{1000 * fnum(r, 'throw_total_m'):.0f} | {r['fidelity']} | {r['seed']} | "
                   f"{r['model_version']} | {study_model_options(r['study'])} |")
    out.append("")
    out.append("Options: the study's `model:` settings (docs/models.md); `preset` = awake soil and "
               "the step's safety factor 0.5. Rows of model 0.3.0 and earlier at a tilt other than 0 "
               "kept the lowest point at depth and had the opposite tilt sign (0.3.0's +10 deg is "
               "0.4.0's -10 deg with `tilt_pivot: lowest_point`).\n")


def probe_result(path):
    """Draft, vertical and lateral force (N) and the total throw (m) of one probe output file
    (its RESULT and THROW lines), or None when the file is missing."""
    full = os.path.join(DIRECT, path)
    if not os.path.exists(full):
        return None
    text = open(full).read()
    m = re.search(r"draft ([-\d.]+) se ([-\d.]+) vert ([-\d.]+)", text)
    t = re.search(r"THROW total ([-\d.]+) .* left ([-\d.]+) right ([-\d.]+) lat ([-\d.]+)", text)
    return {"draft_n": float(m.group(1)), "draft_n_se": float(m.group(2)),
            "vertical_n": float(m.group(3)), "lateral_n": float(t.group(4)),
            "throw_total_m": float(t.group(1)), "throw_left_m": float(t.group(2)),
            "throw_right_m": float(t.group(3))}


# The tilt study at the paper fidelity with the disc turned about its centre (docs/scenarios.md,
# "Tilt"): run with model 0.3.0 as the equivalent placement, its tilt sign the opposite of 0.4.0's
# and the cut set R (1 - cos t) shallower; the upright point is the probe run of the same bed and
# settings.
TILT_CENTRE_STUDIES = ("repro-disc-paper-tilt-centre-10", "repro-disc-paper-tilt-centre-20")
TILT_UPRIGHT_PROBE = "sleep/paper/sleep_safety0.8_s1_model030.txt"


def section_paper_tilt_centre(out):
    rows = [r for r in read_direct("paper-service.csv") if r["study"] in TILT_CENTRE_STUDIES]
    upright = probe_result(TILT_UPRIGHT_PROBE)
    if not rows or upright is None:
        return
    pfc = read_csv("disc_pfc_model.csv")
    out.append("The tilt study at the paper fidelity with the disc turned about the centre of its "
               "cutting face (docs/scenarios.md, \"Tilt\"; sleeping soil, safety 0.8, seed 1, the "
               "preset bed of 205,082 balls). The tilted rows ran with model 0.3.0 as the equivalent "
               "placement (stored as tilt -t, its sign the opposite of 0.4.0's, at depth 37.5 - "
               "152.5 (1 - cos t) mm); the upright row is the probe run "
               f"`direct/{TILT_UPRIGHT_PROBE}`. The throw is the total width of the thrown "
               "soil (left + right of the furrow line; 0.3.0 drew that line under the lowest point, "
               "0.4.0 under the centre, which moves the two sides, not their sum, while soil lies "
               "on both sides of either line):\n")
    out.append("| tilt (deg, 0.4.0) | cut depth (mm) | draft (N) | PFC | vs PFC | vertical (N) | PFC | "
               "vs PFC | lateral (N) | throw (mm) | source |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|")
    points = [(0.0, 37.5, upright, "probe, furrow-0.3.0")]
    for r in rows:
        points.append((-float(r["tilt_angle_deg"]), 1000 * float(r["depth_m"]), r,
                       f"`{r['study']}`, {r['model_version']}"))
    for tilt, depth_mm, r, source in sorted(points, key=lambda p: p[0]):
        p = {q: pfc_value(pfc, "tilt", q, gang_deg=10.0, tilt_deg=tilt, depth_mm=37.5)
             for q in ("draft_force", "vertical_force")}
        d = float(r["draft_n"])
        v = abs(float(r["vertical_n"]))
        out.append(f"| {tilt:g} | {depth_mm:.2f} | {num(d)} ± {num(float(r['draft_n_se']))} | "
                   f"{num(p['draft_force'])} | {rel(d, p['draft_force'])} | {num(v)} | "
                   f"{num(p['vertical_force'])} | {rel(v, p['vertical_force'])} | "
                   f"{num(float(r['lateral_n']))} | {1000 * float(r['throw_total_m']):.0f} | {source} |")
    out.append("")


# The soils read at the paper fidelity, each over every disc point of the study's PFC tables it
# ran: (soil, its studies in direct/paper-service.csv, a probe run for the shared point or None).
# The tilt-centre studies ran with model 0.3.0 as the equivalent placement (their tilt stored as
# -t, section_paper_tilt_centre); their PFC point is 0.4.0's tilt t at 37.5 mm.
PAPER_SOILS = (
    ("the preset: poured with friction (solid fraction 0.56 at 5 mm), bonded",
     ("repro-disc-paper-gang-fast", "repro-disc-paper-depth") + TILT_CENTRE_STUDIES,
     TILT_UPRIGHT_PROBE),
    ("the dense packing, poured frictionless (0.64 at 5 mm; the study: 0.62), bonded",
     ("repro-disc-paper-dense-gang",), None),
    ("the same dense packing without bonds",
     ("repro-disc-paper-dense-unbonded", "repro-disc-paper-dense-unbonded-tilt",
      "repro-disc-paper-dense-unbonded-depth"), None),
    ("`sandy_loam_pfc`: the preset's packing and Table 1 with the bond radius multiplier 0.7 "
     "(pb_rmul, unstated; the loop's leading input)",
     ("repro-disc-paper-bond-radius-0.7-tilt", "repro-disc-paper-bond-radius-0.7-gang-ends",
      "repro-disc-paper-bond-radius-0.7-gang-5", "repro-disc-paper-bond-radius-0.7-depth"), None),
)
PFC_FORCES = (("draft_force", "draft_n", "draft"), ("vertical_force", "vertical_n", "vertical"),
              ("lateral_force", "lateral_n", "lateral"))


def paper_soil_points(studies, probe):
    """{(gang, tilt, depth_mm): row} of one soil's paper rows, at the PFC point each ran."""
    points = {}
    for r in read_direct("paper-service.csv"):
        if r["study"] not in studies:
            continue
        g, t, d = float(r["gang_angle_deg"]), float(r["tilt_angle_deg"]), 1000 * float(r["depth_m"])
        if r["study"] in TILT_CENTRE_STUDIES:
            # model 0.3.0 measured the sides of the throw from the line under the lowest point,
            # which a tilt moves R sin t off the centre's (the study's reading): the total only
            t, d = -t, 37.5
            r = dict(r, throw_left_m="", throw_right_m="")
        points[(g, t, round(d, 1))] = r
    if probe is not None and probe_result(probe) is not None:
        points[(10.0, 0.0, 37.5)] = probe_result(probe)
    return points


def section_paper_soils(out):
    """Each soil reading against every number of the study's PFC disc tables it has a paper row
    for: the mean absolute relative error per table and quantity, and the trends' signs."""
    pfc = [r for r in read_csv("disc_pfc_model.csv")
           if r["quantity"] in {q for q, _, _ in PFC_FORCES} and ";" not in r["tilt_deg"]]
    tables = ("tilt", "gang", "depth")
    verticals = pfc_shared_point_verticals(read_csv("disc_pfc_model.csv"))[0]
    out.append("Every force of the study's PFC disc tables (tilt, gang and depth studies; "
               f"`docs/reproduction/study-data/disc_pfc_model.csv`, {len(pfc)} numbers, the tilt "
               "study's vertical forces at 10 and 20 deg derived) against each soil read at the "
               "paper fidelity (the rows above; 5 mm grains, the study's bin and bed, seed 1, one run "
               "a point; the shared point is in both the tilt and the gang table). Mean absolute "
               "relative error over the numbers a soil has a row for, n of N; the last column "
               f"leaves out the tilt study's three vertical forces, which rest on its "
               f"{num(verticals[0])} N at the shared point (the two others derived from it), where "
               f"its gang and depth sweeps give {num(verticals[1])} and {num(verticals[2])} N (the "
               "grain-size section):\n")
    columns = [(t, q, key, lab) for t in tables for q, key, lab in PFC_FORCES
               if any(r["study"] == t and r["quantity"] == q for r in pfc)]
    head = (["soil"] + [f"{t} study, {lab}" for t, _, _, lab in columns]
            + ["all", "all but the tilt study's vertical"])
    out.append("| " + " | ".join(head) + " |")
    out.append("|" + "---|" * len(head))
    trends = []
    for soil, studies, probe in PAPER_SOILS:
        points = paper_soil_points(studies, probe)
        if not points:
            continue
        cells, every, but_tilt_vertical = [], [], []
        for t, q, key, _ in columns:
            refs = [r for r in pfc if r["study"] == t and r["quantity"] == q]
            errs = []
            for r in refs:
                row = points.get((float(r["gang_deg"]), float(r["tilt_deg"]),
                                  round(float(r["depth_mm"]), 1)))
                if row is None:
                    continue
                v = float(row[key])
                v = abs(v) if q == "vertical_force" else v
                errs.append(abs(v - float(r["value"])) / abs(float(r["value"])))
            every += errs
            if (t, q) != ("tilt", "vertical_force"):
                but_tilt_vertical += errs
            cells.append(f"{100 * sum(errs) / len(errs):.0f} % ({len(errs)}/{len(refs)})"
                         if errs else f"- (0/{len(refs)})")
        n_but = sum(1 for r in pfc if (r["study"], r["quantity"]) != ("tilt", "vertical_force"))
        cells.append(f"{100 * sum(every) / len(every):.0f} % ({len(every)}/{len(pfc)})")
        cells.append(f"{100 * sum(but_tilt_vertical) / len(but_tilt_vertical):.0f} % "
                     f"({len(but_tilt_vertical)}/{n_but})" if but_tilt_vertical else f"- (0/{n_but})")
        out.append(f"| {soil} | " + " | ".join(cells) + " |")
        trends.append(f"- {soil}: " + "; ".join(paper_soil_trends(points)) + ".")
    out.append("")
    out.append("The trends the study's PFC model shows, per soil (PFC: draft and vertical force "
               "falling with the tilt and the throw rising; the lateral force changing sign between "
               "gang 0 and 5 deg; the draft growing from 12.5 to 75 mm as d^2.15):\n")
    out.extend(trends + [""])


def paper_soil_trends(points):
    """The signs of one soil's tilt, gang and depth trends, from the points it ran."""
    said = []
    tilts = [points.get((10.0, t, 37.5)) for t in (0.0, 10.0, 20.0)]
    if all(tilts):
        def trend(key, what, magnitude=False, scale=1.0):
            v = [scale * (abs(float(r[key])) if magnitude else float(r[key])) for r in tilts]
            word = ("falls" if v[0] > v[1] > v[2] else "rises" if v[0] < v[1] < v[2]
                    else "is not monotonic")
            return f"{what} {word} with the tilt ({' / '.join(f'{x:.3g}' for x in v)})"
        said += [trend("draft_n", "draft (N)"), trend("vertical_n", "vertical force (N)", True),
                 trend("throw_total_m", "the thrown band's whole width (mm, both sides of the "
                       "furrow; the study read the thrown side's edge)", scale=1000)]
        if all(r.get("throw_right_m") not in (None, "") for r in tilts):
            said.append(trend("throw_right_m", "the thrown side's edge (mm from the line under "
                              "the disc's centre, the study's reading)", scale=1000))
    gangs = sorted(g for g, t, d in points if t == 0 and d == 37.5)
    if len(gangs) >= 2 and gangs[0] == 0:
        lat = [float(points[(g, 0.0, 37.5)]["lateral_n"]) for g in gangs[:2]]
        changes = (lat[0] < 0) != (lat[1] < 0)
        said.append(f"the lateral force {'changes' if changes else 'keeps its'} sign between gang "
                    f"{gangs[0]:g} and {gangs[1]:g} deg ({lat[0]:.3g} / {lat[1]:.3g} N)")
    shallow, deep = points.get((10.0, 0.0, 12.5)), points.get((10.0, 0.0, 75.0))
    if shallow and deep:
        k = math.log(float(deep["draft_n"]) / float(shallow["draft_n"])) / math.log(6)
        said.append(f"the draft grows from 12.5 to 75 mm as d^{k:.2f}")
    return said or ["no trend run"]


def section_loop_pfc(out):
    """The loop fitted against the study's own PFC tables (direct/loop-pfc*/: the report JSON of
    furrow_loop_run; the shared run cache names the model version of every run)."""
    out.append("## The study's unstated inputs, fitted by the loop to its PFC tables (local driver)\n")
    ran = False
    for folder, what in LOOP_PFC_RUNS:
        path = os.path.join(DIRECT, folder, "loop.json")
        if os.path.exists(path):
            with open(path) as f:
                section_loop_report(out, json.load(f), folder, what, loop_versions(folder))
            ran = True
    if not ran:
        out.append("Not run yet (`docs/reproduction/direct/loop-pfc/loop.json`).\n")


def loop_stage_ranking(out, rep):
    """One stage of a loop report: its candidates' ranking, its decision and its fit."""
    out.append("| rank | candidate | kind | status | parameter | sigma | delta chi2 | delta BIC |")
    out.append("|---|---|---|---|---|---|---|---|")
    for c in rep["ranking"]:
        out.append(f"| {c['rank']} | `{c['effect']}` | {c.get('kind', 'effect')} | {c['status']} | "
                   f"{num(c['parameter'], '{:.3g}')}{' (bound)' if c.get('at_bound') else ''} | "
                   f"{num(c['parameter_sigma'], '{:.2g}')} | {num(c['delta_chi2'], '{:.1f}')} | "
                   f"{num(c['delta_bic'], '{:.1f}')} |")
    out.append("")
    out.append(f"Decision: {rep['decision']}\n")
    fitted = rep.get("fitted")
    if fitted:
        out.append(f"Fitted `{rep['added_effect']}` = {fitted['parameter']:.3g} +- {fitted['sigma']:.2g} "
                   f"(95 % {fitted['low95']:.3g} .. {fitted['high95']:.3g}); verdict `{rep['verdict']}`.\n")


def section_loop_report(out, rep, folder, what, versions):
    opts = rep.get("options", {})
    sims = rep.get("simulations")
    total = sum(sims.values()) if isinstance(sims, dict) else sims
    out.append(f"### `{folder}`: {what}\n")
    out.append(f"*`furrow_loop_run` (docs/loop.md) on `datasets/study_pfc_disc.csv`, the study's PFC "
               f"numbers (SIMULATED, not measured), at the `{rep['fidelity']}` fidelity, common bed "
               f"seed {opts.get('base_seed', '1')} and {opts.get('replicates', '?')} replicate seeds, "
               f"model {', '.join(sorted(versions)) or 'not recorded'}; {total} simulations asked "
               f"for (runs shared with an earlier loop come from the run cache). Commands and the rows "
               f"left out: `docs/reproduction/direct/loop-pfc/README.md`. Candidates: the study's "
               f"unstated inputs (kind \"unstated input\") beside the registry's effects.*\n")
    loop_stage_ranking(out, rep)
    for k, stage in enumerate(rep.get("further_stages", [])):
        out.append(f"Stage {k + 2} (one more candidate on top of the fitted ones, "
                   f"`base_effects` {stage.get('options', {}).get('base_effects', '?')}; its "
                   f"baseline the previous stage's final runs):\n")
        loop_stage_ranking(out, stage)
    if rep.get("further_stages"):
        out.append(f"Verdict of the whole loop: `{rep['verdict']}`; \"after\" below is after the "
                   f"last effect added.\n")
    after = rep.get("after") or {}
    after_obs = {(o["row_id"], o["output"]): o for o in after.get("observations", [])}
    out.append("| row | output | PFC (N) | furrow before (N) | before vs PFC | furrow after (N) | after vs PFC |")
    out.append("|---|---|---|---|---|---|---|")
    for o in rep["before"]["observations"]:
        a = after_obs.get((o["row_id"], o["output"]))
        out.append(f"| {o['row_id']} | {o['output']} | {o['measured']:.2f} | {o['model']:.2f} | "
                   f"{rel(o['model'], o['measured'])} | {num(a['model'] if a else None)} | "
                   f"{rel(a['model'], o['measured']) if a else '-'} |")
    out.append("")
    out.append("| output | n | RMSE before (N) | MARE before | RMSE after (N) | MARE after | MARE after, cross-validated |")
    out.append("|---|---|---|---|---|---|---|")
    after_err = {e["output"]: e for e in after.get("errors", [])}

    def pct(v):
        return "-" if v is None else f"{100 * v:.0f} %"
    for e in rep["before"]["errors"]:
        a = after_err.get(e["output"], {})
        out.append(f"| {e['output']} | {e['n']} | {e['rmse']:.2f} | {pct(e['mare'])} | "
                   f"{num(a.get('rmse'))} | {pct(a.get('mare'))} | {pct(a.get('mare_cv'))} |")
    out.append("")


def section_direct(out):
    """Runs made with the scenario runner directly (docs/reproduction/direct/README.md), not
    through the service: each row carries its fidelity, seed and wall time."""
    blade = read_direct("blade.csv")
    out.append("## Blade against the planar wedge (scenario runner, direct)\n")
    if not blade:
        out.append("Not run yet (`docs/reproduction/direct/blade.csv`).\n")
    else:
        out.append("*Scenario runner run directly (`docs/reproduction/direct/README.md`); the study has "
                   "no PFC blade numbers, so the reference is the McKyes / Godwin-Spoor wedge "
                   "(PHYSICS.md section 10) at phi = 21 / 28 / 35 deg (delta = 13.3 / 26.6 / 26.6 deg), "
                   "with gamma from the bed's solid fraction. Relative error against phi = 28 deg. Down force = "
                   "the soil's vertical force on the blade, positive downwards (the wedge's V). Conditions "
                   "of the quasi-static check (`tests/scenarios/blade_test.cpp`): unbonded sandy loam at "
                   "10 g and 0.5 m/s; wall times on a machine at load ~12 (1 thread).*\n")
        out.append("| rake (deg) | blade | depth (mm) | width (mm) | speed (m/s) | gravity (g) | soil | draft furrow (N) | draft wedge phi 21 / 28 / 35 (N) | draft vs phi 28 | down force furrow (N) | down force wedge phi 28 (N) | fidelity | seed | particles | wall (s) | model |")
        out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in blade:
            d = fnum(r, "draft_n")
            w = [fnum(r, k) for k in ("wedge_phi21_n", "wedge_phi28_n", "wedge_phi35_n")]
            v = fnum(r, "vertical_n")
            out.append(f"| {float(r['rake_deg']):g} | {r['blade']} | {1000 * float(r['depth_m']):g} | {1000 * float(r['width_m']):g} | "
                       f"{float(r['speed_m_s']):g} | {float(r['gravity_g']):g} | {r['soil']} | "
                       f"{num(d)} ± {num(fnum(r, 'draft_se_n'))} | {' / '.join(num(x, '{:.1f}') for x in w)} | "
                       f"{rel(d, w[1])} | {num(None if v is None else -v)} | {num(fnum(r, 'wedge_phi28_vertical_n'))} | "
                       f"`{r['fidelity']}` | {r['seed']} | {r['particles']} | {num(fnum(r, 'run_s'), '{:.0f}')} | "
                       f"{r.get('model_version') or 'not recorded'} |")
        out.append("")
    section_screen(out)
    section_paper_service(out)
    section_paper_tilt_centre(out)
    section_paper_soils(out)
    section_loop_pfc(out)
    hoe = read_direct("hoe.csv")
    out.append("## Hoe openers (scenario runner, direct)\n")
    if not hoe:
        out.append("Not run yet (`docs/reproduction/direct/hoe.csv`).\n")
        return
    out.append("*Scenario runner run directly (`docs/reproduction/direct/README.md`, rows transcribed by "
               "`hoe_collect.py`), one seed each on one shared bed. Soil: the clay preset with its bonds' "
               "tensile strength and cohesion times the factor the vane calibration found "
               "(docs/reproduction/notes.md). Vertical = the size of the vertical force; throw by the rule "
               "of docs/measurements.md. The study gives the draft only in figures (not compared). Wall "
               "times of the tool runs alone (the bed was prepared once).*\n")
    pfc = read_csv("hoe_pfc_model.csv")

    def p(opener, q):
        for r in pfc:
            if r["opener"] == opener and r["quantity"] == q and r["value"]:
                return float(r["value"])
        return None

    out.append("| opener | soil | depth (mm) | speed (m/s) | draft furrow (N) | vertical furrow (N) | vertical PFC (N) | vs PFC | lateral furrow (N) | throw furrow (mm) | throw PFC (mm) | throw field (mm) | vs field | throw height furrow (mm) | fidelity | seed | wall (s) | model |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    field = {r["zone"]: r for r in read_csv("hoe_field_measured.csv")}
    for r in hoe:
        o = r["opener"]
        v = fnum(r, "vertical_n")
        v = None if v is None else abs(v)
        t = fnum(r, "throw_total_m")
        t = None if t is None else 1000 * t
        h = fnum(r, "throw_height_m")
        f = float(field["average"]["soil_throw_mm"]) if o == "single_shoot_spread" else None
        out.append(f"| {o} | {r.get('soil', 'clay')} | {1000 * float(r['depth_m']):g} | {float(r['speed_m_s']):g} | "
                   f"{num(fnum(r, 'draft_n'))} ± {num(fnum(r, 'draft_se_n'))} | {num(v)} | "
                   f"{num(p(o, 'vertical_force'))} | {rel(v, p(o, 'vertical_force'))} | {num(fnum(r, 'lateral_n'))} | "
                   f"{num(t, '{:.0f}')} | {num(p(o, 'soil_throw_total'), '{:.0f}')} | {num(f, '{:.1f}')} | {rel(t, f)} | "
                   f"{num(None if h is None else 1000 * h, '{:.0f}')} | `{r['fidelity']}` | {r['seed']} | "
                   f"{num(fnum(r, 'run_s'), '{:.0f}')} | {r.get('model_version') or 'not recorded'} |")
    out.append("")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", help="furrow SQLite store")
    ap.add_argument("--store", metavar="JSON",
                    help="instead of --db: the stores' compact export (store_export.py)")
    ap.add_argument("--direct-into", metavar="MD",
                    help="without a store: replace the direct-runner sections of an already "
                         "rendered reproduction.md (from its first direct section on) and print it")
    ap.add_argument("--keep-from", metavar="MD",
                    help="with --db: a section this store has no result for keeps its text from "
                         "this earlier rendering (marked as carried over)")
    args = ap.parse_args()
    if args.direct_into:
        with open(args.direct_into) as f:
            text = f.read()
        # The vane section comes from the direct runs when the store has no calibration study.
        v0 = text.find(VANE_HEADING)
        v1 = text.find("\n## ", v0 + 1)
        if v0 >= 0 and v1 >= 0 and ("Not run yet" in text[v0:v1]
                                    or "Scenario runner run directly" in text[v0:v1]):
            vane = []
            section_vane(None, vane)
            text = text[:v0] + "\n".join(vane) + text[v1:]
        cut = text.find("## Blade against the planar wedge (scenario runner, direct)")
        out = [text[:cut].rstrip("\n") + "\n" if cut >= 0 else text.rstrip("\n") + "\n"]
        section_direct(out)
        print("\n".join(out))
        return 0
    if bool(args.db) == bool(args.store):
        ap.error("give one of --db and --store (or --direct-into)")
    if args.db:
        db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
        db.row_factory = sqlite3.Row
    else:
        db = open_store_export(args.store)
    out = ["# The study reproduced\n",
           "Generated by `docs/reproduction/render.py --store docs/reproduction/store.json` from "
           "stored furrow results (studies in `docs/reproduction/studies/`, run by "
           "`docs/reproduction/run`; the stores' summaries and metrics committed in compact form by "
           "`docs/reproduction/store_export.py`) and the study's "
           "numbers (`docs/reproduction/study-data/`, transcribed from the study). Each table says which "
           "fidelity, seed and model version produced furrow's numbers. Differences from the study are "
           "discussed in `docs/reproduction/notes.md`.\n"]
    section_vane(db, out)
    section_disc(db, out)
    section_hoe(db, out)
    section_direct(out)
    text = "\n".join(out)
    if args.keep_from:
        with open(args.keep_from) as f:
            text = keep_sections(text, f.read(), args.keep_from)
    print(text)


def split_sections(text):
    """(heading, body) pairs at each '## ' heading; the part before the first one has heading ''."""
    parts, heading, body = [], "", []
    for line in text.split("\n"):
        if line.startswith("## "):
            parts.append((heading, body))
            heading, body = line, []
        else:
            body.append(line)
    parts.append((heading, body))
    return parts


def keep_sections(new, old, old_name):
    """Stores are not committed and each session holds part of the results: a section this store
    has no study for ("Not run yet") keeps an earlier rendering's section when that one had
    results, marked as carried over. Nothing is changed in the carried text, which names its own
    study, fidelity, seed and model version."""
    old_sections = dict(split_sections(old))
    out = []
    for heading, body in split_sections(new):
        prev = old_sections.get(heading)
        missing = any(l.startswith("Not run yet") for l in body)
        had = prev is not None and not any(l.startswith("Not run yet") for l in prev)
        if heading and missing and had:
            already = any(l.startswith("*Carried over unchanged") for l in prev)
            body = prev if already else (
                ["", f"*Carried over unchanged from an earlier rendering (`{old_name}`): this "
                     f"store has no result for it; rerun the study to regenerate it.*"] + prev)
        elif heading and had and not missing:
            body = body + carried_subsections(body, prev, old_name)
        out.append((heading, body))
    return "\n".join("\n".join(([h] if h else []) + b) for h, b in out)


def carried_subsections(new_body, old_body, old_name):
    """The '### ' subsections of an earlier rendering of a section (one per fidelity and soil)
    that the new rendering lacks: a store that ran one of a section's studies keeps the others'
    earlier results, each marked as carried over."""
    def subsections(body):
        subs, cur = [], None
        for line in body:
            if line.startswith("### "):
                cur = [line]
                subs.append(cur)
            elif cur is not None:
                cur.append(line)
        return subs
    have = {sub[0] for sub in subsections(new_body)}
    kept = []
    for sub in subsections(old_body):
        if sub[0] in have:
            continue
        marker = f"*Carried over unchanged from an earlier rendering (`{old_name}`).*"
        already = any(l.startswith("*Carried over unchanged") for l in sub)
        body = sub[1:]
        while body and not body[0].strip():
            body = body[1:]
        kept += [sub[0], ""] + ([] if already else [marker, ""]) + body
    return kept


if __name__ == "__main__":
    sys.exit(main())
