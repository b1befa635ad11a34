#!/usr/bin/env python3
"""Renders docs/reproduction.md from stored furrow results and the study's numbers.

    docs/reproduction/render.py --db furrow-data/furrow.db > docs/reproduction.md
    docs/reproduction/render.py --direct-into docs/reproduction.md > new.md  (direct runs only)

Reads the dashboard view `run_results` (docs/dashboards.md) for the latest succeeded study of
each reproduction name (repro-*), and the study's own numbers from docs/reproduction/study-data/.
Prints nothing it did not read: a missing study is reported as missing, never filled in.
The vane calibration comes from the store when it holds `repro-vane-calibration`, else from the
direct runs in docs/reproduction/direct/vane.csv (`--direct-into` then re-renders it too).
"""
import argparse
import csv
import math
import os
import sqlite3
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "study-data")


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
    return f"{100.0 * (a - b) / abs(b):+.1f} %"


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
        out.append("| tilt (deg) | draft furrow (N) | draft PFC (N) | vertical furrow (N) | vertical PFC (N) | lateral furrow (N) | throw furrow (mm) |")
        out.append("|---|---|---|---|---|---|---|")
        for r in runs:
            t = r["tilt_angle_deg"]
            out.append(f"| {t:.0f} | {num(r['draft_n'])} ± {num(r['draft_n_se'])} | "
                       f"{num(pfc_value(pfc, 'tilt', 'draft_force', tilt_deg=t))} | "
                       f"{num(abs(r['vertical_n']) if r['vertical_n'] is not None else None)} | "
                       f"{num(pfc_value(pfc, 'tilt', 'vertical_force', tilt_deg=t))} | "
                       f"{num(r['lateral_n'])} | {num(r['throw_total_m'] and 1000 * r['throw_total_m'], '{:.0f}')} |")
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

    for name, axis, label, unit, scale, key in (
            ("repro-disc-gang", "gang_angle_deg", "gang angle", "deg", 1.0, "gang_deg"),
            ("repro-disc-depth", "depth_m", "depth", "mm", 1000.0, "depth_mm")):
        pfc_study = "gang" if axis == "gang_angle_deg" else "depth"
        out.append(f"## Disc opener: {label} sweep\n")
        study, runs = latest_runs(db, name)
        if not runs:
            out.append(f"Not run yet (`{name}`).\n")
            continue
        out.append(provenance(study, runs))
        out.append(f"| {label} ({unit}) | draft furrow (N) | draft PFC (N) | vertical furrow (N) | vertical PFC (N) | lateral furrow (N) | lateral PFC (N) |")
        out.append("|---|---|---|---|---|---|---|")
        for r in runs:
            x = r[axis] * scale
            pt = {key: x}
            out.append(f"| {x:g} | {num(r['draft_n'])} ± {num(r['draft_n_se'])} | "
                       f"{num(pfc_value(pfc, pfc_study, 'draft_force', **pt))} | "
                       f"{num(abs(r['vertical_n']) if r['vertical_n'] is not None else None)} | "
                       f"{num(pfc_value(pfc, pfc_study, 'vertical_force', **pt))} | "
                       f"{num(r['lateral_n'])} | {num(pfc_value(pfc, pfc_study, 'lateral_force', **pt))} |")
        out.extend([""] + failures(db, study))
        d = [r["draft_n"] for r in runs]
        rising = all(b >= a for a, b in zip(d, d[1:]))
        out.append("")
        out.append(f"Trend check (reported, not tuned): draft {'rises' if rising else 'does not rise monotonically'} "
                   f"with {label} in furrow; the study reports draft and lateral force rising with {label}.\n")


def section_hoe(db, out):
    pfc = read_csv("hoe_pfc_model.csv")
    field = {r["zone"]: r for r in read_csv("hoe_field_measured.csv")}
    out.append("## Hoe openers at 38 mm and 2.22 m/s (clay)\n")
    study, runs = latest_runs(db, "repro-hoe-openers")
    if not runs:
        out.append("Not run yet (`repro-hoe-openers`).\n")
        return
    out.append(provenance(study, runs))
    out.append("| opener | draft furrow (N) | draft PFC (N) | vertical furrow (N) | vertical PFC (N) | lateral furrow (N) | lateral PFC (N) | throw furrow (mm) | throw PFC (mm) | throw height furrow (mm) | throw height PFC (mm) |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|")

    def p(opener, q):
        for r in pfc:
            if r["opener"] == opener and r["quantity"] == q and r["value"]:
                return float(r["value"])
        return None

    for r in runs:
        opener = (r["tool"] or "").replace("hoe:", "")
        mm = lambda v: None if v is None else 1000 * v
        out.append(f"| {opener} | {num(r['draft_n'])} | {num(p(opener, 'draft_force'))} | "
                   f"{num(abs(r['vertical_n']) if r['vertical_n'] is not None else None)} | {num(p(opener, 'vertical_force'))} | "
                   f"{num(r['lateral_n'])} | {num(p(opener, 'lateral_force'))} | "
                   f"{num(mm(r['throw_total_m']), '{:.0f}')} | {num(p(opener, 'soil_throw_total'), '{:.0f}')} | "
                   f"{num(mm(r['throw_height_m']), '{:.0f}')} | {num(p(opener, 'vertical_throw_height'), '{:.0f}')} |")
        if opener == "single_shoot_spread" and r["throw_total_m"] is not None:
            f = float(field["average"]["soil_throw_mm"])
            out.append("")
            out.append(f"Field validation (single shoot spread): furrow throw {1000 * r['throw_total_m']:.0f} mm "
                       f"vs field {f:.1f} mm ({rel(1000 * r['throw_total_m'], f)}); the study's PFC model gave "
                       f"243.9 mm (+14.8 %).\n")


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


def section_vane_direct(out, cal):
    """The calibration run with the scenario runner directly (docs/reproduction/direct/vane.csv)."""
    rows = read_direct("vane.csv")
    if not rows:
        out.append("Not run yet (`repro-vane-calibration` through the service, or "
                   "`docs/reproduction/direct/vane.csv`).\n")
        return
    cal_rows = [r for r in rows if r["role"] == "calibration"]
    checks = [r for r in rows if r["role"] != "calibration"]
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
        broken = int(r["bonds_broken_tension"]) + int(r["bonds_broken_shear"])
        out.append(f"| {sci(e)} | {t:.4f} | {num(fnum(r, 'residual_torque_nm'), '{:.4f}')} | "
                   f"{float(r['mean_torque_nm']):.4f} ± {float(r['mean_torque_se_nm']):.4f} | {line:.3f} | "
                   f"{t / line:.2f} | {broken} ({100.0 * broken / int(r['bonds']):.0f} %) of {r['bonds']} | "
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


def section_vane(db, out):
    out.append(VANE_HEADING + "\n")
    cal = {r["quantity"]: float(r["value"]) for r in read_csv("vane_calibration.csv")}
    study, runs = (None, []) if db is None else latest_runs(db, "repro-vane-calibration")
    if not runs:
        section_vane_direct(out, cal)
        return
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
        n = len(xs)
        mx, my = sum(xs) / n, sum(ys) / n
        sxx = sum((x - mx) ** 2 for x in xs)
        sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
        slope = sxy / sxx if sxx > 0 else float("nan")
        icpt = my - slope * mx
        ss_res = sum((y - (slope * x + icpt)) ** 2 for x, y in zip(xs, ys))
        ss_tot = sum((y - my) ** 2 for y in ys)
        r2 = 1 - ss_res / ss_tot if ss_tot > 0 else float("nan")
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
        out.append("| rake (deg) | blade | depth (mm) | width (mm) | speed (m/s) | gravity (g) | soil | draft furrow (N) | draft wedge phi 21 / 28 / 35 (N) | draft vs phi 28 | down force furrow (N) | down force wedge phi 28 (N) | fidelity | seed | particles | wall (s) |")
        out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in blade:
            d = fnum(r, "draft_n")
            w = [fnum(r, k) for k in ("wedge_phi21_n", "wedge_phi28_n", "wedge_phi35_n")]
            v = fnum(r, "vertical_n")
            out.append(f"| {float(r['rake_deg']):g} | {r['blade']} | {1000 * float(r['depth_m']):g} | {1000 * float(r['width_m']):g} | "
                       f"{float(r['speed_m_s']):g} | {float(r['gravity_g']):g} | {r['soil']} | "
                       f"{num(d)} ± {num(fnum(r, 'draft_se_n'))} | {' / '.join(num(x, '{:.1f}') for x in w)} | "
                       f"{rel(d, w[1])} | {num(None if v is None else -v)} | {num(fnum(r, 'wedge_phi28_vertical_n'))} | "
                       f"`{r['fidelity']}` | {r['seed']} | {r['particles']} | {num(fnum(r, 'run_s'), '{:.0f}')} |")
        out.append("")
    hoe = read_direct("hoe.csv")
    out.append("## Hoe openers (scenario runner, direct)\n")
    if not hoe:
        out.append("Not run yet (`docs/reproduction/direct/hoe.csv`).\n")
        return
    pfc = read_csv("hoe_pfc_model.csv")

    def p(opener, q):
        for r in pfc:
            if r["opener"] == opener and r["quantity"] == q and r["value"]:
                return float(r["value"])
        return None

    out.append("| opener | depth (mm) | speed (m/s) | draft furrow (N) | vertical furrow (N) | vertical PFC (N) | vs PFC | lateral furrow (N) | throw furrow (mm) | throw PFC (mm) | throw field (mm) | vs field | throw height furrow (mm) | fidelity | seed | wall (s) |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    field = {r["zone"]: r for r in read_csv("hoe_field_measured.csv")}
    for r in hoe:
        o = r["opener"]
        v = fnum(r, "vertical_n")
        v = None if v is None else abs(v)
        t = fnum(r, "throw_total_m")
        t = None if t is None else 1000 * t
        h = fnum(r, "throw_height_m")
        f = float(field["average"]["soil_throw_mm"]) if o == "single_shoot_spread" else None
        out.append(f"| {o} | {1000 * float(r['depth_m']):g} | {float(r['speed_m_s']):g} | "
                   f"{num(fnum(r, 'draft_n'))} ± {num(fnum(r, 'draft_se_n'))} | {num(v)} | "
                   f"{num(p(o, 'vertical_force'))} | {rel(v, p(o, 'vertical_force'))} | {num(fnum(r, 'lateral_n'))} | "
                   f"{num(t, '{:.0f}')} | {num(p(o, 'soil_throw_total'), '{:.0f}')} | {num(f, '{:.1f}')} | {rel(t, f)} | "
                   f"{num(None if h is None else 1000 * h, '{:.0f}')} | `{r['fidelity']}` | {r['seed']} | "
                   f"{num(fnum(r, 'run_s'), '{:.0f}')} |")
    out.append("")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", help="furrow SQLite store")
    ap.add_argument("--direct-into", metavar="MD",
                    help="without a store: replace the direct-runner sections of an already "
                         "rendered reproduction.md (from its first direct section on) and print it")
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
    if not args.db:
        ap.error("--db is required (or --direct-into)")
    db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    out = ["# The study reproduced\n",
           "Generated by `docs/reproduction/render.py --db <store>` from stored furrow results "
           "(studies in `docs/reproduction/studies/`, run by `docs/reproduction/run`) and the study's "
           "numbers (`docs/reproduction/study-data/`, transcribed from the study). Each table says which "
           "fidelity, seed and model version produced furrow's numbers. Differences from the study are "
           "discussed in `docs/reproduction/notes.md`.\n"]
    section_vane(db, out)
    section_disc(db, out)
    section_hoe(db, out)
    section_direct(out)
    print("\n".join(out))


if __name__ == "__main__":
    sys.exit(main())
