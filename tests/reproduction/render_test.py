#!/usr/bin/env python3
"""render.py against a synthetic store built from server/schema.cpp's SQL (so a schema change
that breaks the renderer fails here). The numbers are made up for the test and chosen so that
each expected string follows by hand: relative error (a - b) / b, a lateral force that changes
sign between 0 and 5 deg, a draft that falls once. Usage: render_test.py SOURCE_DIR"""
import os
import re
import sqlite3
import subprocess
import sys
import tempfile

src = sys.argv[1]
render = os.path.join(src, "docs", "reproduction", "render.py")
schema = open(os.path.join(src, "server", "schema.cpp")).read()
# The schema's SQL names run and study states by their contract names (server/sql_states.h); the
# server puts in the enums' numbers, and so does this test, from the same .proto.
states = dict(re.findall(r"\b((?:RUN|STUDY)_STATE_[A-Z]+) = (\d+);",
                         open(os.path.join(src, "proto", "furrow", "v1", "study_service.proto")).read()))
schema = re.sub(r"\b(?:RUN|STUDY)_STATE_[A-Z]+\b", lambda m: states[m.group(0)], schema)
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def make_store(path):
    db = sqlite3.connect(path)
    for sql in re.findall(r'R"sql\((.*?)\)sql"', schema, re.S):
        db.executescript(sql)
    seq = [0]

    def study(sid, name, fidelity):
        seq[0] += 1
        db.execute("INSERT INTO studies (study_id, seq, name, kind, fidelity, seed, priority, state, "
                   "spec, runs_total, created_unix_ms) VALUES (?, ?, ?, 'sweep', ?, 1, 0, 3, x'', 1, ?)",
                   (sid, seq[0], name, fidelity, seq[0]))

    def run(sid, i, tool, gang, depth, draft, vertical, lateral, left=None, right=None, height=None):
        rid = f"{sid}-r{i}"
        db.execute("INSERT INTO runs (run_id, study_id, idx, label, tool, tool_kind, fidelity, seed, "
                   "gang_angle_deg, tilt_angle_deg, depth_m, speed_m_s, spec, priority, queue_seq, "
                   "state, updated_unix_ms) VALUES (?, ?, ?, '', ?, ?, 'test', 1, ?, 0, ?, 2.22, x'', 0, 0, 3, 1)",
                   (rid, sid, i, tool, tool.split(":")[0], gang, depth))
        total = None if left is None else left + right
        db.execute("INSERT INTO summaries (run_id, attempt, summary, draft_n, draft_n_se, vertical_n, "
                   "vertical_n_se, lateral_n, lateral_n_se, throw_left_m, throw_right_m, throw_total_m, "
                   "throw_height_m, particles, steps, timestep_s, bed_seconds, run_seconds, "
                   "model_version, created_unix_ms) VALUES (?, 1, x'', ?, 0.5, ?, 0.5, ?, 0.5, ?, ?, ?, ?, "
                   "5184, 20000, 7e-6, 0, 100, 'furrow-test', 1)",
                   (rid, draft, vertical, lateral, left, right, total, height))

    study("st-gang", "repro-disc-gang", "test")
    # draft 14.07 at 0 deg: (14.07 - 9.38) / 9.38 = +50.0 %; falls once, 25 -> 30.
    for i, (g, d, lat) in enumerate([(0, 14.07, -10), (5, 20, 28), (10, 30, 45), (15, 38, 80),
                                     (20, 47, 90), (25, 66, 100), (30, 60, 110)]):
        run("st-gang", i, "disc", g, 0.0375, d, -40, lat)
    study("st-hoe", "repro-hoe-openers", "mini")
    # spread throw 0.1 + 0.1224 = 222.4 mm against the field's 212.4 mm: +4.7 %.
    for i, o in enumerate(["single_shoot_spread", "double_shoot_side_band"]):
        run("st-hoe", i, "hoe:" + o, 0, 0.038, 300, -50, 5, 0.1, 0.1224, 0.1)
    db.commit()


with tempfile.TemporaryDirectory() as tmp:
    store = os.path.join(tmp, "furrow.db")
    make_store(store)
    old = os.path.join(tmp, "old.md")
    with open(old, "w") as f:
        f.write("# old\n\n## Disc opener: depth sweep\n\n*old depth provenance*\n\n| old row |\n\n"
                "## Disc opener: gang angle sweep\n\n*old gang text that must not survive*\n")
    out = subprocess.run([sys.executable, render, "--db", store, "--keep-from", old],
                         capture_output=True, text=True)
    check(out.returncode == 0, f"render exited {out.returncode}: {out.stderr}")
    md = out.stdout
    check("| 0 | test | 70 | 14.07 ± 0.50 | 9.38 | +50.0 % |" in md, "gang 0 deg row with +50.0 %")
    # The shared point (10 deg gang, 0 tilt, 37.5 mm) in the grain-size table: draft 30 against
    # the tilt study's PFC 19.10 N: (30 - 19.10) / 19.10 = +57.1 %.
    check("| 10 | test | 0.24 x 0.30 | `repro-disc-gang` | 5184 | 30.00 ± 0.50 | +57.1 % |" in md,
          "grain-size row of the shared point")
    check("the lateral force changes sign between 0 and 5 deg" in md, "lateral sign change")
    check("draft does not rise monotonically with gang angle (falls at 25 -> 30)" in md, "draft trend")
    check("Not run yet (`repro-disc-tilt`)." in md, "missing tilt study reported as missing")
    check("*old depth provenance*" in md and "Carried over unchanged" in md, "depth carried over")
    check("old gang text that must not survive" not in md, "a stored section is not replaced")
    check("| 100 / 122 | 222 |" in md, "spread throw per side and total")
    check("| average | 982.0 | 25.0 | 2.14 | 212.4 | +4.7 % | +14.8 % |" in md, "field validation row")
    check("### At the `mini` fidelity" in md, "hoe fidelity heading")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("reproduction_render_test: 1 passed, 0 failed")
