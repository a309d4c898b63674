//! Study files: designs expanded, values scaled, hashes, errors with lines.

use std::path::Path;

use sinew_study::{Study, StudyError};

fn fixture() -> std::path::PathBuf {
    super::root().join("tests/fixtures/studies/forearm_short_study.yaml")
}

/// A study file beside the fixture scenario (so its relative paths resolve).
fn write_study(dir: &Path, text: &str) -> std::path::PathBuf {
    let scen = super::root().join("tests/fixtures/studies/forearm_short.yaml");
    let s = std::fs::read_to_string(&scen).unwrap().replace("../../../models/forearm/forearm.yaml", &super::root().join("models/forearm/forearm.yaml").display().to_string());
    std::fs::write(dir.join("base.yaml"), s).unwrap();
    let p = dir.join("study.yaml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn factorial_fixture_expands_to_eight_scaled_runs() {
    let s = Study::load(&fixture()).unwrap();
    assert_eq!(s.runs.len(), 8);
    assert_eq!(s.parameters[0].base, Some(624.3));
    // Run 0: factor 0.7 of the model's 624.3 N, E from the grid's first value.
    assert_eq!(s.runs[0].values, vec![0.7 * 624.3, 15.0e9]);
    assert_eq!(s.runs[1].values, vec![0.7 * 624.3, 19.0e9]);
    assert_eq!(s.runs[7].values, vec![1.3 * 624.3, 19.0e9]);
    assert_eq!(s.shard(1, 3), vec![1, 4, 7]);
    let r = s.resolve(3).unwrap();
    let m: serde_yaml::Value = serde_yaml::from_str(&r.model_yaml).unwrap();
    assert_eq!(m["muscles"][0]["max_isometric_force"].as_f64(), Some(0.9 * 624.3));
    assert_eq!(m["flexible_links"][0]["youngs_modulus"].as_f64(), Some(19.0e9));
    // Every run's inputs differ, so do their hashes; the same run hashes the same.
    let mut hashes: Vec<String> = (0..8).map(|i| s.resolve(i).unwrap().hash).collect();
    assert_eq!(s.resolve(3).unwrap().hash, hashes[3]);
    assert_eq!(hashes[0].len(), 64);
    hashes.sort();
    hashes.dedup();
    assert_eq!(hashes.len(), 8);
}

#[test]
fn joint_latin_hypercube_is_reproducible() {
    let dir = tempfile::tempdir().unwrap();
    let text = "scenario: base.yaml\ndesign: joint\nsamples: 10\nseed: 4\nparameters:\n  - path: model.muscles.biceps.max_isometric_force\n    mode: scale\n    distribution: { log_normal: { median: 1.0, sigma: 0.2 } }\n  - path: scenario.initial_state.joints.elbow.q\n    distribution: { uniform: { low: 0.0, high: 0.5 } }\n";
    let p = write_study(dir.path(), text);
    let a = Study::load(&p).unwrap();
    let b = Study::load(&p).unwrap();
    assert_eq!(a.runs.len(), 10);
    assert_eq!(a.runs, b.runs);
    // One sample per tenth of [0, 0.5] in the uniform dimension.
    let mut strata: Vec<usize> = a.runs.iter().map(|r| (r.values[1] / 0.05).floor() as usize).collect();
    strata.sort_unstable();
    assert_eq!(strata, (0..10).collect::<Vec<_>>());
    let r = a.resolve(0).unwrap();
    let sc: serde_yaml::Value = serde_yaml::from_str(&r.scenario_yaml).unwrap();
    assert_eq!(sc["initial_state"]["joints"]["elbow"]["q"].as_f64(), Some(a.runs[0].values[1]));
}

/// The line of the offending parameter's `path:` in the study file.
fn line_of(e: &StudyError) -> Option<usize> {
    e.line()
}

#[test]
fn errors_name_the_study_line() {
    let dir = tempfile::tempdir().unwrap();
    let bad_path = "scenario: base.yaml\nparameters:\n  - path: model.muscles.biceps.max_isometric_force\n    values: [600]\n  # a comment\n  - path: model.muscles.bicep.optimal_fiber_length\n    values: [0.1]\n";
    let e = Study::load(&write_study(dir.path(), bad_path)).unwrap_err();
    assert_eq!(line_of(&e), Some(6), "{e}");
    let text = e.to_string();
    assert!(text.contains("study.yaml:6: parameters[1].path") && text.contains("found `bicep`"), "{text}");

    let wrong_type = "scenario: base.yaml\nparameters:\n  - { path: model.flexible_links.forearm.tip_body, values: [1.0] }\n";
    let e = Study::load(&write_study(dir.path(), wrong_type)).unwrap_err();
    assert_eq!(line_of(&e), Some(3), "{e}");
    assert!(e.to_string().contains("a mapping"), "{e}");

    let not_a_number = "scenario: base.yaml\nparameters:\n  - path: model.muscles.biceps.max_isometric_force\n    values: [big]\n";
    let e = Study::load(&write_study(dir.path(), not_a_number)).unwrap_err();
    assert_eq!(line_of(&e), Some(4), "serde's own line: {e}");

    let joint_mismatch = "scenario: base.yaml\ndesign: joint\nparameters:\n  - path: model.muscles.biceps.max_isometric_force\n    values: [600, 700]\n  - path: model.muscles.triceps.max_isometric_force\n    values: [600, 700, 800]\n";
    let e = Study::load(&write_study(dir.path(), joint_mismatch)).unwrap_err();
    assert_eq!(line_of(&e), Some(6), "{e}");

    let integer = "scenario: base.yaml\nparameters:\n  - path: model.flexible_links.forearm.elements\n    values: [1.5]\n";
    let s = Study::load(&write_study(dir.path(), integer)).unwrap();
    let e = s.resolve(0).unwrap_err();
    assert_eq!(line_of(&e), Some(3), "{e}");
    assert!(e.to_string().contains("an integer"), "{e}");
}
