#!/usr/bin/env python3
"""The "measured" dataset of the loop experiment in docs/loop.md ("The loop at the test fidelity
on a free-rolling disc"), from the data studies on a server (data-seed-101.yaml .. 104, and for
the speed rows data-speed-seed-101.yaml .. 104 as well; each operating point must have one run on
every bed): per operating point, the mean over the four beds of draft, |vertical| and lateral force, with
their sd over the beds and count 4 (the loop then uses sd / 2 as the row's standard error,
docs/datasets.md). Every number comes from the stored runs; the header says which.

  FURROW_SERVER=HOST:PORT make_dataset.py STUDY_ID ... > free_rolling_test.csv
"""
import json
import math
import subprocess
import sys
from collections import defaultdict

FURROW = "build/client/furrow"
# The loop's outputs as the service maps a run's summary (server/loop_convert.cpp,
# outputs_from_summary): the vertical force as its magnitude.
OUTPUTS = {"draft_n": lambda s: s["draft_n"]["mean"],
           "vertical_n": lambda s: abs(s["vertical_n"]["mean"]),
           "lateral_n": lambda s: s["lateral_n"]["mean"]}


def results(study):
    out = subprocess.run([FURROW, "results", "--format", "json", study], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def row_id(gang, depth, speed):
    """g<gang>_d<depth mm>, with _v<speed> for a speed other than the grid's 2.22 m/s."""
    return f"g{gang:g}_d{depth * 1000:g}" + ("" if speed == 2.22 else f"_v{speed:g}")


def main(studies):
    values = defaultdict(lambda: defaultdict(list))  # (gang, depth, speed) -> output -> [per bed]
    beds = defaultdict(set)  # (gang, depth, speed) -> the seeds (beds) its values came from
    provenance = set()
    for study in studies:
        res = results(study)
        if res["study"]["state"] != "STUDY_STATE_SUCCEEDED":
            sys.exit(f"{study} is {res['study']['state']}, not succeeded")
        for run in res["runs"]:
            p = run["spec"]["point"]
            key = (p.get("gang_angle_deg", 0.0), p.get("depth_m", 0.0), p.get("speed_m_s", 0.0))
            s = run["summary"]
            provenance.add((s["model_version"], s["fidelity"]))
            beds[key].add(run["spec"]["seed"])
            for name, get in OUTPUTS.items():
                values[key][name].append(get(s))
    print("# furrow dataset (format: docs/datasets.md). SIMULATED, NOT MEASURED: furrow itself with")
    print("# the disc rolling freely on a 0.3 N m bearing (docs/loop/free-rolling-test/), the effect the")
    speeds = ", ".join(f"{v:g}" for v in sorted({k[2] for k in values}))
    print(f"# loop is not told about; soil sandy_loam_pfc in a 0.28 m wide bin, tilt 0, {speeds} m/s.")
    print("# Each value is the mean over beds 101 - 104 (studies " + ", ".join(studies) + "),")
    print("# sd over the four beds, count 4. Made by " + ", ".join(
        f"{m} at the {f} fidelity" for m, f in sorted(provenance)) + ".")
    print("row_id,tool,soil,gang_deg,tilt_deg,depth_m,speed_m_s,output,value,sd,count")
    all_beds = set().union(*beds.values())
    for (gang, depth, speed), outs in sorted(values.items()):
        row = row_id(gang, depth, speed)
        for name, v in outs.items():
            if len(v) != len(all_beds) or beds[(gang, depth, speed)] != all_beds:
                sys.exit(f"{row} {name}: {len(v)} runs on beds {sorted(beds[(gang, depth, speed)])},"
                         f" expected one on each of {sorted(all_beds)}")
            mean = sum(v) / len(v)
            sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1))
            print(f"{row},disc,sandy_loam_pfc,{gang:g},0,{depth:g},{speed:g},{name},"
                  f"{mean:.6g},{sd:.4g},{len(v)}")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1:])
