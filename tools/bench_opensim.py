#!/usr/bin/env python3
"""sinew against OpenSim 4.6 on the same rigid forearm: real-time factors at
equal accuracy, side by side in one run.

The model is the one of `tests/fixtures/opensim/muscle_forward/forearm_thelen2003`:
arm26's r_ulna_radius_hand as one rigid body on a PinJoint at arm26's elbow,
driven by BRA, TRIlat and BICshort (Thelen2003Muscle, arm26's parameters and
path points, no wrapping) under the fixture's excitation bursts, 1 s from
q = 0.5 rad. OpenSim builds it in code exactly as the fixture script does;
sinew runs the committed `forearm_thelen2003.yaml` (muscles
`opensim_thelen2003`, OpenSim's own equations).

For each side the script integrates the 1 s at a ladder of tolerances,
samples the elbow angle every 10 ms, and measures

* the error: max |q - q_ref| over the samples, q_ref the fixture's OpenSim run
  at accuracy 1e-10 (itself within 5e-8 rad of its 1e-9 run);
* the wall time of the integration: OpenSim's `Manager.integrate` calls
  (model building and `initSystem` excluded); sinew's whole run as
  `summary.json` reports it (`wall_time`: integration with its output rows,
  model loading excluded), from the `sinew` binary.

and prints both real-time factors (simulated seconds per wall second) at the
loosest tolerance that keeps the error below 1e-4 rad. One core each (sinew is
single-threaded; OpenSim's integrator is too).

Needs the `opensim` package (pip install opensim) and a built sinew
(cargo build --release -p sinew). Run from the repository root:

    python3 tools/bench_opensim.py
"""

import csv
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import opensim_muscle_forward as omf  # noqa: E402  (the fixture's model builder)
import opensim as osim  # noqa: E402

FIXTURE = "tests/fixtures/opensim/muscle_forward/forearm_thelen2003"
SINEW = os.environ.get("SINEW", "target/release/sinew")
SAMPLE_DT = 0.01
ERROR_BOUND = 1e-4  # rad
OPENSIM_ACCURACIES = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
SINEW_RTOLS = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
REPEATS = 3  # best of, for the wall time


def reference():
    with open(FIXTURE + ".json") as f:
        d = json.load(f)
    step = int(round(SAMPLE_DT / d["setup"]["sample_interval"]))
    return d, d["t"][::step], d["series"]["q"][::step]


def opensim_run(accuracy, times):
    defn = omf.model_defs()["forearm_thelen2003"]
    model, excitations = omf.build(defn)
    state = model.initSystem()
    coord = model.getCoordinateSet().get(0)
    ms = model.getMuscles()
    for i, ex in enumerate(excitations):
        ms.get(i).setActivation(state, ex["values"][0])
    model.equilibrateMuscles(state)
    manager = osim.Manager(model)
    manager.setIntegratorMethod(getattr(osim.Manager, "IntegratorMethod_" + omf.INTEGRATOR))
    manager.setIntegratorAccuracy(accuracy)
    manager.initialize(state)
    q = [coord.getValue(state)]
    t0 = time.perf_counter()
    for t in times[1:]:
        q.append(coord.getValue(manager.integrate(t)))
    return q, time.perf_counter() - t0


def sinew_scenario(d, rtol, path):
    lines = [
        "description: rigid forearm of arm26 under the OpenSim fixture's excitation bursts",
        "model: %s" % os.path.abspath(FIXTURE + ".yaml"),
        "duration: %r" % d["setup"]["duration"],
        "output_interval: %r" % SAMPLE_DT,
        "initial_state:",
        "  joints:",
        "    elbow: { q: %r, s: 0.0 }" % d["model"]["q0"],
        "  muscles:",
    ]
    for ex in d["excitations"]:
        lines.append("    %s: { activation: %r }" % (ex["muscle"], ex["values"][0]))
    lines.append("excitations:")
    for ex in d["excitations"]:
        lines.append("  %s: { table: { t: %s, u: %s } }" % (ex["muscle"], json.dumps(ex["times"]), json.dumps(ex["values"])))
    lines += ["integrator:", "  method: bdf", "  rtol: %r" % rtol, "  atol: %r" % (rtol * 1e-2)]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def sinew_run(d, rtol, tmp):
    scen = os.path.join(tmp, "forearm_thelen2003_%g.yaml" % rtol)
    out = os.path.join(tmp, "out_%g" % rtol)
    sinew_scenario(d, rtol, scen)
    subprocess.run([SINEW, "run", scen, "--out", out, "--quiet", "--no-publish", "--no-plots"],
                   check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "timeseries.csv")) as f:
        q = [float(r["elbow.q"]) for r in csv.DictReader(f)]
    return q, summary["wall_time"]


def best(runs):
    """(error, wall) of each tolerance; the loosest within the bound."""
    ok = [r for r in runs if r[1] <= ERROR_BOUND]
    return min(ok, key=lambda r: r[2]) if ok else None


def main():
    d, times, q_ref = reference()
    duration = d["setup"]["duration"]
    print("rigid forearm (arm26 BRA, TRIlat, BICshort; Thelen2003Muscle), %g s, samples every %g s" % (duration, SAMPLE_DT))
    print("%-8s %-10s %12s %12s %10s" % ("tool", "tolerance", "error [rad]", "wall [s]", "RTF"))
    rows = {"opensim": [], "sinew": []}
    for acc in OPENSIM_ACCURACIES:
        walls, q = [], None
        for _ in range(REPEATS):
            q, w = opensim_run(acc, times)
            walls.append(w)
        err = max(abs(a - b) for a, b in zip(q, q_ref))
        rows["opensim"].append((acc, err, min(walls)))
    with tempfile.TemporaryDirectory() as tmp:
        for rtol in SINEW_RTOLS:
            walls, q = [], None
            for _ in range(REPEATS):
                q, w = sinew_run(d, rtol, tmp)
                walls.append(w)
            if len(q) != len(q_ref):
                sys.exit("sinew wrote %d rows, expected %d" % (len(q), len(q_ref)))
            err = max(abs(a - b) for a, b in zip(q, q_ref))
            rows["sinew"].append((rtol, err, min(walls)))
    for tool, rs in rows.items():
        for tol, err, wall in rs:
            print("%-8s %-10g %12.3e %12.4f %10.0f" % (tool, tol, err, wall, duration / wall))
    print()
    for tool, rs in rows.items():
        b = best(rs)
        if b is None:
            print("%s: no tolerance reached %g rad" % (tool, ERROR_BOUND))
        else:
            print("%s: %.0fx real time at tolerance %g (error %.1e rad <= %g)" % (tool, duration / b[2], b[0], b[1], ERROR_BOUND))


if __name__ == "__main__":
    main()
