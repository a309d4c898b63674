"""The Python package against the files and the command line of sinew.

Each comparison is with something the Python layer does not compute: the
model YAML's own numbers, the CSV files the run wrote (numbers that read back
bit for bit, docs/outputs.md), the `sinew` program's error text and its live
publication, and the direction physics dictates for a stronger muscle.
"""

import csv
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import sinew
from conftest import short_scenario


def read_csv(path):
    """Header and rows of a CSV file, numbers parsed by Python's float (exact for shortest round-trip output)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


# ---------------------------------------------------------------- Model.load


def test_model_load_names_and_parameters(root):
    m = sinew.Model.load(root / "models/forearm/forearm.yaml")
    assert m.name == "forearm"
    assert "elbow" in m.joints
    assert m.coordinates == ["elbow"]
    assert m.muscles[0] == "biceps" and len(m.muscles) == 3
    assert m.bones == ["forearm"]
    bone = m.bone("forearm")
    # The numbers written in models/forearm/forearm.yaml, exactly.
    assert bone["length"] == 0.27
    assert bone["youngs_modulus"] == 17.0e9
    assert bone["second_moment_of_area"] == 2.6e-9
    assert bone["elements"] == 1
    assert m.muscle("biceps")["yaml"]["max_isometric_force"] == 624.3
    assert m.gravity == [0.0, 0.0, -9.81]
    with pytest.raises(KeyError, match="biceps"):
        m.muscle("nosuch")


def test_model_load_error_is_input_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nurdf: missing.urdf\n")
    with pytest.raises(sinew.InputError) as e:
        sinew.Model.load(bad)
    assert "missing.urdf" in str(e.value) and str(bad) in str(e.value)
    assert isinstance(e.value, sinew.SinewError)


# ---------------------------------------------------------------- run


@pytest.fixture(scope="module")
def short_runs(root, tmp_path_factory):
    """forearm_active for 0.1 s, as written and with the biceps twice as strong."""
    out = tmp_path_factory.mktemp("runs")
    scen = root / "scenarios/forearm_active.yaml"
    base = sinew.run(scen, {"scenario.duration": 0.1}, out=out / "base", plots=False)
    strong = sinew.run(
        scen,
        {"scenario.duration": 0.1, "model.muscles.biceps.max_isometric_force": 2 * 624.3},
        out=out / "strong",
        plots=False,
    )
    return base, strong


def test_duration_override_takes_effect(short_runs):
    base, _ = short_runs
    # 0.1 s at output_interval 0.001 s: rows at k·0.001, k = 0..100.
    assert len(base.time) == 101
    assert base.time[-1] == 0.1
    assert base.summary["duration"] == 0.1
    assert base.summary["status"] == "completed"


def test_stronger_biceps_flexes_faster(short_runs):
    base, strong = short_runs
    # The biceps is the only stimulated muscle and a flexor (positive moment
    # arm about the elbow, q > 0 is flexion): with twice its maximal
    # isometric force (the same activation), its tendon force is larger once
    # it has built up, and the forearm is flexed further at every later time.
    late = base.time >= 0.05
    assert np.all(strong["biceps.tendon_force"][late] > base["biceps.tendon_force"][late])
    assert np.all(strong["elbow.q"][late] > base["elbow.q"][late])
    assert strong["elbow.q"][-1] > base["elbow.q"][-1] > 0.0


def test_arrays_equal_the_files_the_run_wrote(short_runs):
    base, _ = short_runs
    header, rows = read_csv(base.out_dir / "timeseries.csv")
    assert header == base.columns
    # Every number: the CSV holds the shortest decimal reading back to the
    # same f64 (docs/outputs.md), so equality is exact.
    table = np.array([[float(x) for x in r] for r in rows])
    for j, name in enumerate(header):
        assert np.array_equal(table[:, j], base[name]), name
    assert base.dataframe()["elbow.q"].to_numpy().tolist() == base["elbow.q"].tolist()

    header, rows = read_csv(base.out_dir / "strain_profiles.csv")
    prof = base.strain_profiles["forearm"]
    ix, it, ie = header.index("x"), header.index("time"), header.index("surface_strain")
    n_st = len(prof.x)
    assert len(rows) == len(prof.time) * n_st
    for k, r in enumerate(rows):
        i, s = divmod(k, n_st)
        assert float(r[it]) == prof.time[i]
        assert float(r[ix]) == prof.x[s]
        assert float(r[ie]) == prof["surface_strain"][i, s]


def test_arrays_are_the_runs_memory(short_runs):
    base, _ = short_runs
    # Each array's memory is the vector the run filled, handed over through the
    # buffer protocol (no copy): its base is that buffer, and it is read-only.
    a = base["elbow.q"]
    assert isinstance(a.base, sinew._sinew.F64Buffer) and len(a.base) == len(a)
    assert a.dtype == np.float64 and a.flags["C_CONTIGUOUS"] and not a.flags["WRITEABLE"]
    prof = base.strain_profiles["forearm"]
    assert isinstance(prof.values.base.base, sinew._sinew.F64Buffer)  # the reshape is a view


def test_bad_scenario_path_same_message_as_cli(tmp_path, sinew_bin):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(sinew.InputError) as e:
        sinew.run(missing, out=tmp_path / "out")
    cli = subprocess.run([sinew_bin, "run", str(missing), "--no-publish", "--quiet"], capture_output=True, text=True)
    assert cli.returncode == 1
    assert cli.stderr.strip() == f"error: {e.value}"
    assert str(missing) in str(e.value)


def test_bad_override_names_key_and_choices(root, tmp_path):
    scen = root / "scenarios/forearm_active.yaml"
    with pytest.raises(sinew.InputError, match=r"model\.muscles\.nosuch\.max_isometric_force") as e:
        sinew.run(scen, {"model.muscles.nosuch.max_isometric_force": 1.0}, out=tmp_path / "o1")
    # The choices are named (the muscles of the forearm model).
    assert "`nosuch`" in str(e.value) and "biceps, brachialis, triceps" in str(e.value)
    # A value of the wrong type gets the model loader's own message (field, expected, found).
    with pytest.raises(sinew.InputError, match="max_isometric_force"):
        sinew.run(scen, {"model.muscles.biceps.max_isometric_force": "strong"}, out=tmp_path / "o2")
    with pytest.raises(sinew.InputError, match="starting with `model.` or `scenario.`"):
        sinew.run(scen, {"duration": 1.0}, out=tmp_path / "o3")
    # Nothing was run: no output directory.
    assert not (tmp_path / "o1").exists()


def test_integration_failure_keeps_partial_result(root, tmp_path):
    scen = root / "scenarios/forearm_active.yaml"
    # The provoked failure of the CLI suite (crates/sinew/tests/suite/cli.rs):
    # an explicit method at the loosest tolerances on this stiff system, the
    # forearm flung at 1000 rad/s: a fiber collapses within some 20 ms.
    overrides = {
        "scenario.duration": 1.0,
        "scenario.excitations": {"biceps": {"constant": 1.0}},
        "scenario.initial_state.joints.elbow": {"q": 0.5, "s": 1000.0},
        "scenario.integrator": {"method": "tsit45", "rtol": 0.1, "atol": 0.01},
    }
    out = tmp_path / "fail"
    with pytest.raises(sinew.IntegrationError) as e:
        sinew.run(scen, overrides, out=out, plots=False)
    msg = str(e.value)
    assert msg.startswith("integration failed at t = ")
    assert f"(results up to the failure are in {out})" in msg
    partial = e.value.result
    assert partial.status == "failed"
    header, rows = read_csv(out / "timeseries.csv")
    assert len(rows) == len(partial.time) >= 2
    assert [float(r[header.index("elbow.q")]) for r in rows] == partial["elbow.q"].tolist()


def test_ctrl_c_stops_a_long_run_and_keeps_its_files(root, tmp_path):
    scen = root / "scenarios/forearm_ballistic.yaml"  # 10 s simulated: several seconds of wall time
    out = tmp_path / "interrupted"
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sinew.run(scen, out=out, plots=False)
    elapsed = time.monotonic() - start
    timer.cancel()
    # Stopped within the signal-check period (50 ms) plus one sample's work, far before the end.
    assert elapsed < 3.0
    summary = (out / "summary.json").read_text()
    assert '"status": "failed"' in summary
    _, rows = read_csv(out / "timeseries.csv")
    assert 0 < len(rows) < 10001


# ---------------------------------------------------------------- live


def test_live_subscriber_reads_a_cli_run(root, tmp_path, sinew_bin, monkeypatch):
    # Private iceoryx2 root: runner and subscriber agree through SINEW_LIVE_ROOT.
    monkeypatch.setenv("SINEW_LIVE_ROOT", str(tmp_path / "iox"))
    scen = short_scenario(root, tmp_path, "forearm_active", 0.2)
    run_id = f"pytest-{os.getpid()}"
    out = tmp_path / "cli"
    proc = subprocess.Popen(
        [sinew_bin, "run", str(scen), "--out", str(out), "--run-id", run_id, "--wait-for-consumers", "1", "--no-plots", "--quiet"],
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        sub = sinew.live.subscribe(run_id, wait=20.0)
        samples = list(sub)
    finally:
        _, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert sub.outcome["status"] == "completed"
    assert sub.missed == 0
    header, rows = read_csv(out / "timeseries.csv")
    assert sub.columns == header
    # Every published sample is a row of the file, bit for bit.
    assert len(samples) == len(rows)
    for s, r in zip(samples, rows):
        assert np.array_equal(s.row, np.array([float(x) for x in r]))
    assert samples[-1].time == 0.2
    assert samples[-1]["elbow.q"] == float(rows[-1][header.index("elbow.q")])
    with_profiles = [s for s in samples if s.has_profiles]
    assert with_profiles and with_profiles[0].profile("forearm").shape[1] == len(sub.profile_fields["forearm"])


def test_python_run_publishes_live(root, tmp_path, monkeypatch):
    monkeypatch.setenv("SINEW_LIVE_ROOT", str(tmp_path / "iox"))
    run_id = f"pytest-py-{os.getpid()}"
    got = {}

    def consume():
        sub = sinew.live.subscribe(run_id, wait=20.0)
        got["samples"] = list(sub)
        got["outcome"] = sub.outcome

    t = threading.Thread(target=consume)
    t.start()
    res = sinew.run(
        root / "scenarios/forearm_active.yaml",
        {"scenario.duration": 0.3, "scenario.publish_interval": 0.01},
        out=tmp_path / "pub",
        publish=True,
        run_id=run_id,
        wait_for_consumers=1,
        plots=False,
    )
    t.join(timeout=30)
    assert res.run_id == run_id
    assert got["outcome"]["status"] == "completed"
    times = [s.time for s in got["samples"]]
    # publish_interval 0.01 s over 0.3 s: the rows at k·0.01 s, k = 0..30
    # (the run waited for this subscriber, so it gets every one).
    assert times == [res.time[10 * k] for k in range(31)]
    assert times[-1] == 0.3
    for s in got["samples"]:
        k = int(round(s.time / 0.001))
        assert res.time[k] == s.time
        assert np.array_equal(s.row, np.array([res[c][k] for c in res.columns]))


# ---------------------------------------------------------------- sweep


def test_sweep_table_matches_single_runs(root, tmp_path):
    pytest.importorskip("pandas")
    study = root / "tests/fixtures/studies/forearm_short_study.yaml"
    table = sinew.sweep(study, jobs=2, out=tmp_path / "study")
    force, modulus = "model.muscles.biceps.max_isometric_force", "model.flexible_links.forearm.youngs_modulus"
    # 4 biceps factors × 2 Young's moduli (the study file), all completed.
    assert len(table) == 8 and (table["status"] == "completed").all()
    assert sorted(set(table[force])) == sorted(624.3 * f for f in [0.7, 0.9, 1.1, 1.3])
    # A stronger biceps pulls harder: the peak tendon force grows with F_max at either modulus.
    for _, group in table.groupby(modulus):
        g = group.sort_values(force)
        assert g["biceps.tendon_force"].is_monotonic_increasing
    # One row again through sinew.run's overrides: the same peak, bit for bit.
    row = table.iloc[5]
    single = sinew.run(
        root / "tests/fixtures/studies/forearm_short.yaml",
        {force: float(row[force]), modulus: float(row[modulus])},
        out=tmp_path / "single",
        plots=False,
    )
    peak = next(p for p in single.summary["peak_tendon_strain"] if p["muscle"] == "biceps")
    assert peak["force"] == row["biceps.tendon_force"]
    assert sinew.read_study(tmp_path / "study").equals(table)
    with pytest.raises(sinew.InputError):
        sinew.read_study(tmp_path / "not_a_study")
