//! The run budget (`limits` in the scenario): a run over it stops through the
//! failure path, keeps what it wrote, and says which limit stopped it and where
//! it is set; bad limits are input errors naming file, line and field.

use std::path::{Path, PathBuf};

/// `scenarios/forearm_active.yaml` with `limits` added, written into `dir`.
fn with_limits(dir: &Path, limits: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("scenarios/forearm_active.yaml")).unwrap();
    let models = root.join("models");
    let text = text.replace("../models", models.to_str().unwrap());
    let text = if limits.is_empty() { text } else { format!("{text}\nlimits: {limits}\n") };
    let stem: String = limits.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    let path = dir.join(format!("budget{stem}.yaml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn run(scenario: &Path, out: &Path) -> Result<sinew::run::RunReport, Box<dyn std::error::Error + Send + Sync>> {
    let opts = sinew::run::RunOptions { out_dir: out.to_path_buf(), plots: false, progress: false };
    sinew::run::run_scenario(scenario, &opts).map_err(Into::into)
}

fn lines(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path).unwrap().lines().map(String::from).collect()
}

/// 400 evaluations stop the active forearm (it needs a few thousand) early; the rows
/// written are byte for byte those of the unlimited run (the budget only watches), the
/// summary says `failed`, and the error names the limit and its line.
#[test]
fn evaluation_budget_stops_the_run_and_keeps_its_rows() {
    let dir = tempfile::tempdir().unwrap();
    let free = run(&with_limits(dir.path(), ""), &dir.path().join("free")).expect("unlimited run");
    assert_eq!(free.summary.status, "completed");
    let limited = with_limits(dir.path(), "{ max_rhs_evaluations: 400 }");
    let err = run(&limited, &dir.path().join("limited")).expect_err("over budget");
    let msg = format!("{err}");
    let line = lines(&limited).iter().position(|l| l.starts_with("limits:")).unwrap() + 1;
    assert!(msg.contains(&format!("{}:{line}: limits.max_rhs_evaluations = 400", limited.display())), "{msg}");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("limited/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    assert!(summary["error"].as_str().unwrap().contains("run budget exhausted"));
    let end = summary["end_time"].as_f64().unwrap();
    assert!(end > 0.0 && end < 0.5 * free.summary.duration, "stopped at {end}");
    let (a, b) = (lines(&dir.path().join("limited/timeseries.csv")), lines(&dir.path().join("free/timeseries.csv")));
    assert!(a.len() > 2, "rows kept: {}", a.len());
    assert_eq!(a[..], b[..a.len()], "the budget must not change the rows it lets through");

    // The count is the integrator's own (docs/scenario-format.md): a budget of exactly
    // rhs_evaluations + jacobian_rhs_evaluations of the unlimited run lets it complete,
    // one fewer stops it.
    let st = &free.summary.integrator.stats;
    let used = st.rhs_evaluations + st.jacobian_rhs_evaluations;
    let exact = with_limits(dir.path(), &format!("{{ max_rhs_evaluations: {used} }}"));
    assert_eq!(run(&exact, &dir.path().join("exact")).expect("exactly enough").summary.status, "completed");
    let short = with_limits(dir.path(), &format!("{{ max_rhs_evaluations: {} }}", used - 1));
    assert!(run(&short, &dir.path().join("short")).is_err(), "one evaluation short");
}

/// A wall-clock limit of 1 µs is spent before the first step: row 0 is kept and the
/// error names `limits.max_wall_time`.
#[test]
fn wall_time_budget_stops_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let err = run(&with_limits(dir.path(), "{ max_wall_time: 1.0e-6 }"), &dir.path().join("out")).expect_err("over budget");
    assert!(format!("{err}").contains("limits.max_wall_time = 0.000001"), "{err:#}");
    assert!(lines(&dir.path().join("out/timeseries.csv")).len() >= 2, "header and row 0 kept");
}

/// Bad limits are reported before anything is written, with file, line, field,
/// what was expected and what was found.
#[test]
fn bad_limits_are_input_errors() {
    let dir = tempfile::tempdir().unwrap();
    for (limits, needles) in [
        ("{ max_wall_time: -1.0 }", &["limits.max_wall_time", "a wall-clock time [s] > 0", "found -1"][..]),
        ("{ max_rhs_evaluations: 0 }", &["limits.max_rhs_evaluations", "a whole number of evaluations >= 1", "found 0"][..]),
        ("{ max_steps: 10 }", &["max_steps", "max_wall_time"][..]),
    ] {
        let s = with_limits(dir.path(), limits);
        let out = dir.path().join("never");
        let msg = run(&s, &out).expect_err(limits).to_string();
        let line = lines(&s).iter().position(|l| l.starts_with("limits:")).unwrap() + 1;
        assert!(msg.contains(&format!(":{line}")), "{limits}: no line {line} in {msg}");
        for n in needles {
            assert!(msg.contains(n), "{limits}: {n:?} not in {msg}");
        }
        assert!(!out.exists(), "{limits}: nothing written");
    }
}
