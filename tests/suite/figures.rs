//! The figures of a run: `contact_forces.png` where there is contact, and the
//! moments the strain-profile figures single out (contact peaks, joint-stop impacts)
//! against the closed form of a bounce and against the joint's own kinematics.

use std::path::Path;

use sinew::sample::{Layout, RunData};

const G: f64 = 9.80665;

/// `scenarios/<name>.yaml` with `edits` applied, written into `dir` (its model path
/// made absolute).
fn scenario_in(dir: &Path, name: &str, edits: &[(&str, &str)]) -> std::path::PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(root.join(format!("scenarios/{name}.yaml"))).unwrap();
    let models = root.join("models");
    let edits = [("../models", models.to_str().unwrap())].into_iter().chain(edits.iter().copied());
    for (old, new) in edits {
        assert!(text.contains(old), "{name}.yaml has no {old:?}");
        text = text.replace(old, new);
    }
    let path = dir.join(format!("{name}.yaml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// `timeseries.csv` of `dir` read back into the run data the figures are drawn from
/// (every number reads back bit for bit, docs/outputs.md).
fn run_data(dir: &Path) -> RunData {
    let mut rdr = csv::Reader::from_path(dir.join("timeseries.csv")).expect("timeseries.csv");
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    let units = vec![String::new(); header.len()];
    let mut data = RunData::new(Layout { header, units, links: Vec::new(), muscles: Vec::new(), joints: Vec::new() });
    for r in rdr.records() {
        let row: Vec<f64> = r.unwrap().iter().map(|v| v.parse().unwrap()).collect();
        data.push_row(&row);
    }
    data
}

fn is_png_1200_wide(path: &Path) -> bool {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    // PNG signature, then the IHDR chunk: width as a big-endian u32 at byte 16.
    b.starts_with(b"\x89PNG\r\n\x1a\n") && b.len() > 10_000 && u32::from_be_bytes([b[16], b[17], b[18], b[19]]) == 1200
}

/// The ball of `tests/fixtures/contact_bounce.yaml` (1 kg, dropped 5 cm onto an
/// elastic plane): the run writes `contact_forces.png`, and the one contact moment the
/// figures find is the bounce's force peak: after the impact at `t_i = √(2h/g)` (closed
/// form), at mid-episode (an elastic pulse is symmetric; two output intervals of
/// slack, as for the episode in `contact.rs`) and at the same row as `contacts.csv`'s
/// peak (found from the contact records, not from the column).
#[test]
fn run_with_contact_writes_contact_forces_png() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let opts = sinew::run::RunOptions { out_dir: dir.path().to_path_buf(), plots: true, progress: false };
    let report = sinew::run::run_scenario(&root.join("tests/fixtures/contact_bounce.yaml"), &opts).expect("runs");
    let png = dir.path().join("contact_forces.png");
    assert!(report.files.contains(&png), "{:?}", report.files);
    assert!(is_png_1200_wide(&png));

    let data = run_data(dir.path());
    let impacts = sinew::figures::impacts(&data);
    assert_eq!(impacts.len(), 1, "{impacts:?}");
    assert_eq!(impacts[0].what, "ball.0 contact");
    let e = &report.summary.contacts.as_ref().expect("contacts")[0];
    assert_eq!(impacts[0].t, e.peak_time);
    let (t_i, dt) = ((2.0 * 0.05 / G).sqrt(), 1e-4);
    assert!(impacts[0].t > t_i && (impacts[0].t - 0.5 * (e.start + e.end)).abs() <= 2.0 * dt + 1e-12, "{} vs [{}, {}]", impacts[0].t, e.start, e.end);
}

/// No environment, no `contact_forces.png`.
#[test]
fn run_without_contact_writes_no_contact_figure() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = scenario_in(dir.path(), "forearm_active", &[("duration: 1.5", "duration: 0.05")]);
    let out = dir.path().join("out");
    let opts = sinew::run::RunOptions { out_dir: out.clone(), plots: true, progress: false };
    let report = sinew::run::run_scenario(&scenario, &opts).expect("runs");
    assert!(!out.join("contact_forces.png").exists());
    for f in ["joint_angles.png", "tip_deflection.png", "strain_profiles.png", "activation.png", "tendon_force.png", "energy.png"] {
        assert!(report.files.contains(&out.join(f)) && is_png_1200_wide(&out.join(f)), "{f}");
    }
}

/// The forearm released from the horizontal (`scenarios/forearm_ballistic.yaml`, first
/// 1.3 s) swings into its passive extension stop (eq. 2.14) twice. The joint-stop
/// impacts the figures find are the peaks of the stop energy; they must be the rows
/// where the elbow is furthest into the stop, the local minima of `elbow.q` (the
/// elastic stop energy `k1/k2 e^{−k2(θ−θmin)}` falls monotonically with θ there, so
/// both fall on the same output row: exact equality). The activations stay in range.
#[test]
fn joint_stop_impacts_are_the_deepest_rows_into_the_stop() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = scenario_in(dir.path(), "forearm_ballistic", &[("duration: 10.0", "duration: 1.3")]);
    let out = dir.path().join("out");
    let opts = sinew::run::RunOptions { out_dir: out.clone(), plots: false, progress: false };
    sinew::run::run_scenario(&scenario, &opts).expect("runs");
    let data = run_data(&out);
    let q = data.column("elbow.q").unwrap();
    let minima: Vec<f64> = (1..q.len() - 1).filter(|&i| q[i] <= q[i - 1] && q[i] < q[i + 1]).map(|i| data.t[i]).collect();
    let impacts = sinew::figures::impacts(&data);
    println!("impacts {impacts:?}, elbow.q minima at {minima:?}");
    assert_eq!(minima.len(), 2, "two swings into the stop in 1.3 s: {minima:?}");
    assert_eq!(impacts.iter().map(|i| i.t).collect::<Vec<_>>(), minima);
    assert!(impacts.iter().all(|i| i.what == "joint stop"));
    // Unstimulated (u = 0), the activations sit at 0 with the integrator's round-off on
    // the state; the reported activation (the one the force uses) never leaves [0, 1].
    for m in ["biceps", "brachialis", "triceps"] {
        let a = data.column(&format!("{m}.activation")).unwrap();
        assert!(a.iter().all(|&v| (0.0..=1.0).contains(&v)), "{m}: {:?}", a.iter().copied().fold(f64::INFINITY, f64::min));
    }
}
