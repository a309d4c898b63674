//! `sinew sweep`: validation before any run, resume, reproducibility across
//! worker counts, failed runs as rows, collect of shards, the report.
//!
//! The study is `tests/fixtures/studies/forearm_short_study.yaml`: 8 runs of
//! 0.1 s of the active forearm (a few hundredths of a second each).

use std::path::{Path, PathBuf};

use sinew::sweep::{SweepOptions, run_study};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("workspace root")
}

fn fixture() -> PathBuf {
    root().join("tests/fixtures/studies/forearm_short_study.yaml")
}

fn options(dir: &Path, jobs: usize) -> SweepOptions {
    SweepOptions { out_dir: dir.to_path_buf(), jobs, keep_outputs: false, progress: false, shard: None }
}

/// A study file in `dir` on the fixture scenario, with these parameters.
fn study_in(dir: &Path, body: &str) -> PathBuf {
    let scen = std::fs::read_to_string(root().join("tests/fixtures/studies/forearm_short.yaml"))
        .unwrap()
        .replace("../../../models/forearm/forearm.yaml", &root().join("models/forearm/forearm.yaml").display().to_string());
    std::fs::write(dir.join("base.yaml"), scen).unwrap();
    let p = dir.join("study.yaml");
    std::fs::write(&p, format!("scenario: base.yaml\n{body}")).unwrap();
    p
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn one_and_two_workers_give_bitwise_equal_tables_and_resume_redoes_only_what_is_lost() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let one = run_study(&fixture(), &options(&a, 1)).unwrap();
    let two = run_study(&fixture(), &options(&b, 2)).unwrap();
    assert_eq!((one.completed, one.failed, one.reused), (8, 0, 0));
    assert_eq!((two.completed, two.failed), (8, 0));
    for f in ["runs.csv", "runs.parquet"] {
        assert_eq!(read(&a.join(f)), read(&b.join(f)), "{f}: 1 and 2 workers");
    }
    let table = one.table.unwrap();
    assert_eq!(table.rows.len(), 8);
    assert!(table.metrics.contains(&"forearm.max_principal_strain".to_string()));
    // Physics, independent of the sweep code: a stronger biceps pulls
    // harder, so at fixed E (runs 0, 2, 4, 6) the peak biceps tendon force
    // rises with its strength factor.
    let force = table.column("biceps.tendon_force").unwrap();
    assert!(force[0] < force[2] && force[2] < force[4] && force[4] < force[6], "{force:?}");
    // And the bone: bending strain ε = M c / (E I) (Euler–Bernoulli), so at
    // the same muscle force the peak strain scales as 1/E: runs 2k (15 GPa)
    // and 2k+1 (19 GPa). The moments are not quite the same (the beam's own
    // dynamics shift with its frequency ∝ √E): 5 % allows that (2–4 % seen).
    let strain = table.column("forearm.max_principal_strain").unwrap();
    for k in 0..4 {
        let ratio = strain[2 * k + 1] / strain[2 * k];
        assert!((ratio / (15.0 / 19.0) - 1.0).abs() < 0.05, "run {}: ε ratio {ratio}", 2 * k);
    }

    // A kill midway, simulated: one result lost, one cut off mid-write.
    let hash = |i: usize| table.rows[i].hash.clone();
    std::fs::remove_file(a.join("runs").join(hash(2)).join("result.json")).unwrap();
    let cut = a.join("runs").join(hash(5)).join("result.json");
    let text = read(&cut);
    std::fs::write(&cut, &text[..text.len() / 2]).unwrap();
    let again = run_study(&fixture(), &options(&a, 2)).unwrap();
    assert_eq!((again.reused, again.completed, again.failed), (6, 2, 0), "both redone, the others skipped");
    for f in ["runs.csv", "runs.parquet"] {
        assert_eq!(read(&a.join(f)), read(&b.join(f)), "{f} after the resume");
    }
    // No outputs kept by default, and no temporary files left.
    assert!(!a.join("runs").join(hash(0)).join("out").exists());
    let leftovers: Vec<_> = std::fs::read_dir(a.join("runs").join(hash(5))).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers, vec![std::ffi::OsString::from("result.json")]);

    // Shards written separately and collected give the same table.
    let c = tmp.path().join("c");
    for i in 0..3 {
        let o = run_study(&fixture(), &SweepOptions { shard: Some((i, 3)), ..options(&c, 1) }).unwrap();
        assert!(o.table.is_none() && o.selected == [3, 3, 2][i]);
    }
    let collected = sinew::sweep::slurm::collect(&c).unwrap();
    assert!(collected.failed.is_empty() && collected.missing.is_empty());
    sinew::sweep::compare(&a, &c).unwrap();
    // A missing shard is listed.
    std::fs::remove_file(c.join("runs").join(hash(4)).join("result.json")).unwrap();
    let collected = sinew::sweep::slurm::collect(&c).unwrap();
    assert_eq!(collected.missing, vec![4]);
    assert!(sinew::sweep::compare(&a, &c).is_err());

    // The report: a figure per varying metric, the ranked chart, the summary.
    let text = sinew::sweep::report::report(&a, 200, 0).unwrap();
    assert!(text.contains("report:"), "{text}");
    for f in ["sensitivity.png", "sensitivity.csv", "report.md", "biceps.tendon_strain.png"] {
        assert!(a.join("report").join(f).is_file(), "{f}");
    }
    let md = String::from_utf8(read(&a.join("report/report.md"))).unwrap();
    assert!(md.contains("model.muscles.biceps.max_isometric_force"), "{md}");
}

/// A failed run is a row. The failure is the one `cli.rs` provokes: an
/// explicit method at the loosest tolerances flung at 1000 rad/s collapses
/// the biceps fiber within some 20 ms; at rest it completes.
#[test]
fn a_failed_run_is_a_row_and_the_study_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let base = format!(
        "model: {}\nduration: 0.1\noutput_interval: 0.001\nexcitations: {{ biceps: {{ constant: 1.0 }} }}\n\
         initial_state: {{ joints: {{ elbow: {{ q: 0.5, s: 0.0 }} }} }}\nintegrator: {{ method: tsit45, rtol: 0.1, atol: 0.01 }}\n",
        root().join("models/forearm/forearm.yaml").display()
    );
    std::fs::write(tmp.path().join("unstable.yaml"), base).unwrap();
    let p = tmp.path().join("study.yaml");
    std::fs::write(&p, "scenario: unstable.yaml\nparameters:\n  - path: scenario.initial_state.joints.elbow.s\n    values: [0.0, 1000.0, 1.0]\n").unwrap();
    let o = run_study(&p, &options(&tmp.path().join("out"), 2)).unwrap();
    assert_eq!((o.completed, o.failed), (2, 1));
    let t = o.table.unwrap();
    assert_eq!(t.rows.len(), 3);
    let bad = &t.rows[1];
    assert_eq!(bad.status, "failed");
    let err = bad.error.as_deref().unwrap();
    assert!(err.contains("integration failed at t = ") && err.contains("fiber collapsed"), "{err}");
    assert!(err.contains(&format!("(results up to the failure are in runs/{}/out)", bad.hash)), "named relative to the study folder: {err}");
    // Its summary's metrics up to the failure are in the row.
    let end = t.column("end_time").unwrap();
    assert!(end[1] > 0.0 && end[1] < 0.1, "{end:?}");
    assert_eq!((t.rows[0].status.as_str(), t.rows[2].status.as_str()), ("completed", "completed"));
    // Rerunning redoes the failed run (and it fails again), skips the others.
    let again = run_study(&p, &options(&tmp.path().join("out"), 1)).unwrap();
    assert_eq!((again.reused, again.failed), (2, 1));
}

#[test]
fn invalid_values_are_refused_before_any_run_naming_the_study_line() {
    let tmp = tempfile::tempdir().unwrap();
    let p = study_in(tmp.path(), "parameters:\n  - path: model.muscles.biceps.max_isometric_force\n    values: [600.0]\n  - path: model.flexible_links.forearm.youngs_modulus\n    values: [1.7e10, -1.0]\n");
    let out = tmp.path().join("out");
    let err = format!("{:#}", run_study(&p, &options(&out, 1)).unwrap_err());
    assert!(err.contains("study.yaml:3,5: run 1") && err.contains("youngs_modulus = -1"), "{err}");
    assert!(err.contains("youngs_modulus"), "the model validation's own field: {err}");
    assert!(!out.exists(), "nothing ran, nothing written");
    let p = study_in(tmp.path(), "parameters:\n  - path: scenario.initial_state.joints.elbow.q\n    values: [0.1, 5000.0]\n");
    let err = format!("{:#}", run_study(&p, &options(&out, 1)).unwrap_err());
    assert!(err.contains("study.yaml:3: run 1"), "{err}");
    let p = study_in(tmp.path(), "parameters:\n  - path: scenario.initial_state.joints.wrist.q\n    values: [0.1]\n");
    let err = format!("{:#}", run_study(&p, &options(&out, 1)).unwrap_err());
    assert!(err.contains("study.yaml:3: parameters[0].path") && err.contains("one of: elbow"), "{err}");
}
