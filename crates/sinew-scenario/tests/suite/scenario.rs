//! Tests of the scenario format: the shipped scenarios, every excitation
//! kind, every error class, CSV excitations.

use crate::common;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use sinew_scenario::{
    Excitation, FlexInit, IntegratorSettings, JacobianName, MethodName, NameKind, ScenarioError, Table, load,
    load_from_str,
};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const NAME: &str = "scenarios/x.yaml";

/// A valid scenario; tests replace single lines of it.
const GOOD: &str = "\
model: ../models/forearm/forearm.yaml
duration: 1.0
output_interval: 0.01
initial_state:
  joints:
    elbow: { q: 0.5, s: 0.0 }
excitations:
  biceps: { step: { value: 1.0, start: 0.1, end: 0.3 } }
integrator:
  method: bdf
  rtol: 1.0e-6
  atol: 1.0e-8
";

fn err(text: &str) -> ScenarioError {
    match load_from_str(text, NAME, Path::new("scenarios")) {
        Ok(s) => panic!("expected an error, got {s:#?}"),
        Err(e) => e,
    }
}

/// GOOD with line `line` (1-based) replaced by `with` (which may be several lines).
fn replace_line(line: usize, with: &str) -> String {
    let mut lines: Vec<&str> = GOOD.lines().collect();
    lines[line - 1] = with;
    lines.join("\n") + "\n"
}

/// Checks the message shape `scenarios/x.yaml:LINE: FIELD: expected E…, found F…`.
fn check(e: &ScenarioError, line: usize, field: &str, expected: &str, found: &str) {
    common::check(NAME, e, line, field, expected, found);
}

/// Like `check`, without the exact message head.
fn check_parts(e: &ScenarioError, line: usize, field: &str, expected: &str, found: &str) {
    common::check_parts(NAME, e, line, field, expected, found);
}

// ---------------------------------------------------------------------------
// The shipped scenarios

#[test]
fn ballistic_scenario_parses() {
    let path = repo().join("scenarios/forearm_ballistic.yaml");
    let s = load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.name, "forearm_ballistic");
    assert_eq!(
        s.model_path,
        repo().join("scenarios/../models/forearm/forearm.yaml")
    );
    assert_eq!(s.duration, 10.0);
    assert_eq!(s.output_interval, 0.001);
    assert_eq!(s.output_times().len(), 10001);
    assert_eq!(*s.output_times().last().unwrap(), 10.0);
    assert!((s.strain_profile_interval - 0.01).abs() < 1e-15);
    assert_eq!(s.strain_stations, 21);
    let elbow = s.initial_state.joints["elbow"];
    assert_eq!(elbow.q, PI / 2.0);
    assert_eq!(elbow.s, 0.0);
    assert_eq!(s.initial_state.flex, FlexInit::Zero);
    assert!(s.initial_state.muscles.is_empty());
    for t in [0.0, 0.1, 1.0, 3.0] {
        for m in ["biceps", "triceps", "brachialis"] {
            assert_eq!(s.excitation_at(m, t), 0.0);
        }
    }
    assert!(s.excitation_discontinuities().is_empty());
    assert_eq!(
        s.integrator,
        IntegratorSettings {
            method: MethodName::Bdf,
            rtol: 1e-6,
            atol: 1e-8,
            max_step: None,
            jacobian: JacobianName::Model,
        }
    );
    assert_eq!(s.gravity, None);
    assert!(s.extra_joint_torques.is_empty());
}

#[test]
fn active_scenario_parses() {
    let path = repo().join("scenarios/forearm_active.yaml");
    let s = load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.duration, 1.5);
    assert_eq!(s.output_interval, 0.001);
    assert_eq!(s.output_times().len(), 1501);
    assert_eq!(s.initial_state.joints["elbow"].q, 0.0);
    assert_eq!(
        s.excitation("biceps"),
        Some(&Excitation::Step {
            value: 1.0,
            start: 0.0,
            end: 0.25,
            base: 0.0
        })
    );
    assert_eq!(s.excitation_at("biceps", 0.0), 1.0);
    assert_eq!(s.excitation_at("biceps", 0.2499), 1.0);
    assert_eq!(s.excitation_at("biceps", 0.25), 0.0);
    assert_eq!(s.excitation_at("biceps", 1.0), 0.0);
    assert_eq!(s.excitation_at("triceps", 0.1), 0.0);
    assert_eq!(s.excitation_discontinuities(), vec![0.25]);
    assert_eq!(s.integrator.method, MethodName::Bdf);
    assert_eq!((s.integrator.rtol, s.integrator.atol), (1e-6, 1e-8));
    // Names for the runner to check, with lines.
    let m = s.muscle_references();
    assert_eq!(m.len(), 1);
    assert_eq!(
        (m[0].kind, m[0].name.as_str(), m[0].field.as_str()),
        (NameKind::Muscle, "biceps", "excitations.biceps")
    );
    assert_eq!(m[0].line, Some(18));
    let j = s.joint_references();
    assert_eq!(j.len(), 1);
    assert_eq!((j[0].name.as_str(), j[0].line), ("elbow", Some(14)));
    let e = s.name_error(&m[0], "a muscle of model `forearm` (flexor, extensor)");
    assert_eq!(
        e.to_string(),
        format!(
            "{}:18: excitations.biceps: expected a muscle of model `forearm` (flexor, extensor), found `biceps`",
            path.display()
        )
    );
}

// ---------------------------------------------------------------------------
// Excitation kinds

#[test]
fn full_example_with_every_field() {
    let text = "\
description: every field
model: /abs/model.yaml
duration: 2
output_interval: 0.001
strain_profile_interval: 0.05
strain_stations: 11
initial_state:
  joints:
    elbow: { q: 1.0, s: -0.5 }
    wrist: { s: 2.0 }
  flex: static
  muscles:
    biceps: { activation: 0.01 }
excitations:
  biceps: { step: { value: 0.8, start: 0.1, end: 0.25, base: 0.05 } }
  triceps: { constant: 0.3 }
  brachialis: { table: { t: [0, 0.1, 0.2], u: [0, 1, 0] } }
  other: { sine: { offset: 0.5, amplitude: 0.5, frequency: 2.0, phase: 0.5 } }
  open_step: { step: { value: 1 } }
integrator:
  method: tsit45
  rtol: 1.0e-4
  atol: 1.0e-6
  max_step: 0.01
  jacobian: finite_difference
gravity: [0, -9.81, 0]
extra_joint_torques: { elbow: -1.5 }
";
    let s =
        load_from_str(text, "dir/full.yaml", Path::new("dir")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.name, "full");
    assert_eq!(s.description.as_deref(), Some("every field"));
    assert_eq!(s.model_path, PathBuf::from("/abs/model.yaml"));
    assert_eq!(s.duration, 2.0);
    assert_eq!(s.strain_profile_interval, 0.05);
    assert_eq!(s.strain_profile_times().len(), 41);
    assert_eq!(s.strain_stations, 11);
    assert_eq!(s.initial_state.joints["wrist"].q, 0.0);
    assert_eq!(s.initial_state.joints["wrist"].s, 2.0);
    assert_eq!(s.initial_state.joints["elbow"].s, -0.5);
    assert_eq!(s.initial_state.flex, FlexInit::Static);
    assert_eq!(s.initial_state.muscles["biceps"].activation, 0.01);
    assert_eq!(s.integrator.method, MethodName::Tsit45);
    assert_eq!(s.integrator.max_step, Some(0.01));
    assert_eq!(s.integrator.jacobian, JacobianName::FiniteDifference);
    assert_eq!(s.gravity, Some([0.0, -9.81, 0.0]));
    assert_eq!(s.extra_joint_torques["elbow"], -1.5);

    // Step: value on [start, end), base elsewhere.
    let u = |m: &str, t: f64| s.excitation_at(m, t);
    assert_eq!(u("biceps", 0.0), 0.05);
    assert_eq!(u("biceps", 0.0999), 0.05);
    assert_eq!(u("biceps", 0.1), 0.8);
    assert_eq!(u("biceps", 0.2), 0.8);
    assert_eq!(u("biceps", 0.25), 0.05);
    assert_eq!(u("biceps", 5.0), 0.05);
    // Step without end: never ends; default start 0 and base 0.
    assert_eq!(u("open_step", -0.1), 0.0);
    assert_eq!(u("open_step", 0.0), 1.0);
    assert_eq!(u("open_step", 1e9), 1.0);
    // Constant.
    assert_eq!(u("triceps", 0.0), 0.3);
    assert_eq!(u("triceps", 1.7), 0.3);
    // Table: linear between points, held outside.
    assert_eq!(u("brachialis", -1.0), 0.0);
    assert_eq!(u("brachialis", 0.0), 0.0);
    assert!((u("brachialis", 0.05) - 0.5).abs() < 1e-12);
    assert!((u("brachialis", 0.1) - 1.0).abs() < 1e-12);
    assert!((u("brachialis", 0.175) - 0.25).abs() < 1e-12);
    assert_eq!(u("brachialis", 0.2), 0.0);
    assert_eq!(u("brachialis", 7.0), 0.0);
    // Sine: 0.5 + 0.5 sin(2π·2·t + 0.5).
    for t in [0.0, 0.1, 0.37, 1.2] {
        let want = 0.5 + 0.5 * (4.0 * PI * t + 0.5).sin();
        assert!((u("other", t) - want).abs() < 1e-12, "t = {t}");
    }
    // At t = (π/2 − 0.5)/(4π) the sine peaks at exactly 1.
    let t_peak = (PI / 2.0 - 0.5) / (4.0 * PI);
    assert!((u("other", t_peak) - 1.0).abs() < 1e-12);
    // Unlisted muscle.
    assert_eq!(u("nobody", 0.5), 0.0);
    assert_eq!(s.excitation_discontinuities(), vec![0.1, 0.25]);
    // Name references, with lines.
    let j: Vec<(String, Option<usize>)> = s
        .joint_references()
        .into_iter()
        .map(|r| (r.field, r.line))
        .collect();
    assert_eq!(
        j,
        vec![
            ("initial_state.joints.elbow".to_string(), Some(9)),
            ("initial_state.joints.wrist".to_string(), Some(10)),
            ("extra_joint_torques.elbow".to_string(), Some(27)),
        ]
    );
    let m: Vec<(String, Option<usize>)> = s
        .muscle_references()
        .into_iter()
        .map(|r| (r.field, r.line))
        .collect();
    assert!(m.contains(&("excitations.brachialis".to_string(), Some(17))));
    assert!(m.contains(&("excitations.open_step".to_string(), Some(19))));
    assert!(m.contains(&("initial_state.muscles.biceps".to_string(), Some(13))));
    assert_eq!(s.locate("excitations.biceps.step.end"), Some(15));
    assert_eq!(s.locate("integrator.max_step"), Some(24));
    assert_eq!(s.locate("integrator.jacobian"), Some(25));
}

#[test]
fn sine_is_clamped_and_defaults_apply() {
    let text = replace_line(
        8,
        "  biceps: { sine: { offset: 0.8, amplitude: 0.5, frequency: 1.0 } }",
    );
    let text = text.replace(
        "integrator:\n  method: bdf\n  rtol: 1.0e-6\n  atol: 1.0e-8\n",
        "",
    );
    let s = load_from_str(&text, NAME, Path::new("scenarios")).unwrap_or_else(|e| panic!("{e}"));
    // offset 0.8 + 0.5 sin(2π t): at t = 0.25 it would be 1.3 → clamped to 1.
    assert_eq!(s.excitation_at("biceps", 0.25), 1.0);
    // At t = 0.75 it is 0.3; at t = 0 it is 0.8.
    assert!((s.excitation_at("biceps", 0.75) - 0.3).abs() < 1e-12);
    assert!((s.excitation_at("biceps", 0.0) - 0.8).abs() < 1e-12);
    assert_eq!(s.integrator, IntegratorSettings::default());
    assert_eq!(s.integrator.method, MethodName::Radau5);
    // Default strain profile interval: 10 × output_interval.
    assert!((s.strain_profile_interval - 0.1).abs() < 1e-15);
    assert_eq!(s.strain_profile_times().len(), 11);
    assert_eq!(s.output_times().len(), 101);
}

#[test]
fn excitation_api_directly() {
    let tab = Table::new(vec![1.0, 2.0, 4.0], vec![0.2, 0.6, 0.0]).unwrap();
    let e = Excitation::Table(tab.clone());
    assert_eq!(e.eval(0.0), 0.2);
    assert!((e.eval(1.5) - 0.4).abs() < 1e-12);
    assert!((e.eval(3.0) - 0.3).abs() < 1e-12);
    assert_eq!(e.eval(9.0), 0.0);
    assert!(e.eval(f64::NAN).is_nan());
    assert_eq!(tab.times(), &[1.0, 2.0, 4.0]);
    assert!(Table::new(vec![0.0], vec![0.0]).is_err());
    assert!(Table::new(vec![0.0, 0.0], vec![0.0, 1.0]).is_err());
    assert!(Table::new(vec![0.0, 1.0], vec![0.0, 1.5]).is_err());
    assert!(Table::new(vec![0.0, 1.0], vec![0.0]).is_err());
    // eval clamps whatever it is given.
    assert_eq!(Excitation::Constant(1.7).eval(0.0), 1.0);
    assert_eq!(Excitation::Constant(-0.2).eval(0.0), 0.0);
    for m in MethodName::ALL {
        assert_eq!(m.as_str().parse::<MethodName>(), Ok(m));
    }
    assert!("rk4".parse::<MethodName>().is_err());
}

// ---------------------------------------------------------------------------
// CSV excitations

#[test]
fn csv_excitation_from_temp_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("exc.csv"),
        "# excitation of the biceps\ntime, u, other\n0.0, 0.0, 9\n0.5, 1.0, 9\n1.0, 0.5, 9\n",
    )
    .unwrap();
    let scen = dir.path().join("s.yaml");
    std::fs::write(
        &scen,
        GOOD.replace(
            "  biceps: { step: { value: 1.0, start: 0.1, end: 0.3 } }",
            "  biceps: { csv: { file: exc.csv, time_column: time, value_column: u } }\n  triceps:\n    csv: { file: exc.csv }",
        ),
    )
    .unwrap();
    let s = load(&scen).unwrap_or_else(|e| panic!("{e}"));
    let Some(Excitation::Csv { file, table, .. }) = s.excitation("biceps") else {
        panic!()
    };
    assert_eq!(file, &dir.path().join("exc.csv"));
    assert_eq!(table.times(), &[0.0, 0.5, 1.0]);
    assert_eq!(table.values(), &[0.0, 1.0, 0.5]);
    assert!((s.excitation_at("biceps", 0.25) - 0.5).abs() < 1e-12);
    assert!((s.excitation_at("biceps", 0.75) - 0.75).abs() < 1e-12);
    assert_eq!(s.excitation_at("biceps", 2.0), 0.5);
    // Default columns `time` and `u`.
    assert!((s.excitation_at("triceps", 0.75) - 0.75).abs() < 1e-12);
}

fn csv_err(csv: Option<&str>, entry: &str) -> (ScenarioError, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let csv_path = dir.path().join("exc.csv");
    if let Some(c) = csv {
        std::fs::write(&csv_path, c).unwrap();
    }
    let text = replace_line(8, &format!("  biceps: {entry}"));
    let e = load_from_str(&text, NAME, dir.path()).expect_err("should fail");
    (e, csv_path)
}

fn check_csv(
    e: &ScenarioError,
    csv: &Path,
    row: Option<usize>,
    column: Option<&str>,
    expected: &str,
    found: &str,
) {
    check_parts(e, 8, "excitations.biceps.csv", expected, found);
    let ScenarioError::ExcitationFile {
        csv_file,
        row: r,
        column: c,
        ..
    } = e
    else {
        panic!("{e:?}")
    };
    assert_eq!(csv_file, csv);
    assert_eq!(*r, row, "{e}");
    assert_eq!(c.as_deref(), column, "{e}");
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!(
            "{NAME}:8: excitations.biceps.csv: {}",
            csv.display()
        )),
        "{msg}"
    );
    if let Some(r) = row {
        assert!(msg.contains(&format!("{}:{r}", csv.display())), "{msg}");
    }
    if let Some(c) = column {
        assert!(msg.contains(&format!("column `{c}`")), "{msg}");
    }
}

#[test]
fn csv_errors() {
    let entry = "{ csv: { file: exc.csv, time_column: time, value_column: u } }";
    let (e, p) = csv_err(None, entry);
    check_csv(&e, &p, None, None, "a readable CSV file", "");
    let (e, p) = csv_err(Some("time,x\n0,0\n1,1\n"), entry);
    check_csv(
        &e,
        &p,
        Some(1),
        Some("u"),
        "a column named `u`",
        "columns `time`, `x`",
    );
    let (e, p) = csv_err(Some("time,u\n0,0\n0.5,abc\n1,1\n"), entry);
    check_csv(&e, &p, Some(3), Some("u"), "a finite number", "`abc`");
    let (e, p) = csv_err(Some("time,u\n0,0\nnan,0.5\n"), entry);
    check_csv(&e, &p, Some(3), Some("time"), "a finite number", "`nan`");
    let (e, p) = csv_err(Some("time,u\n0,0\n0.5,0.5,7\n"), entry);
    check_csv(&e, &p, Some(3), None, "a well-formed CSV record", "");
    let (e, p) = csv_err(Some("time,u\n0,0\n0.5,0.5\n0.5,1\n"), entry);
    check_csv(
        &e,
        &p,
        Some(4),
        Some("time"),
        "a time > 0.5 (strictly increasing)",
        "0.5",
    );
    let (e, p) = csv_err(Some("time,u\n0,0\n0.5,1.5\n"), entry);
    check_csv(&e, &p, Some(3), Some("u"), "an excitation in [0, 1]", "1.5");
    let (e, p) = csv_err(Some("time,u\n0,0\n"), entry);
    check_csv(&e, &p, None, None, "at least 2 data rows", "1");
}

// ---------------------------------------------------------------------------
// Error classes

#[test]
fn good_base_text_loads() {
    let s = load_from_str(GOOD, NAME, Path::new("scenarios")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        s.model_path,
        Path::new("scenarios/../models/forearm/forearm.yaml")
    );
}

#[test]
fn duration_checks() {
    for (v, found) in [("0", "0"), ("-1", "-1"), (".nan", "NaN"), (".inf", "inf")] {
        let e = err(&replace_line(2, &format!("duration: {v}")));
        assert!(matches!(e, ScenarioError::Invalid { .. }), "{e:?}");
        check(&e, 2, "duration", "a duration [s] > 0", found);
    }
}

#[test]
fn output_interval_checks() {
    let e = err(&replace_line(3, "output_interval: 0"));
    check(&e, 3, "output_interval", "an interval [s] > 0", "0");
    let e = err(&replace_line(3, "output_interval: 2.0"));
    check(&e, 3, "output_interval", "an interval ≤ duration (1)", "2");
    let e = err(&replace_line(
        3,
        "output_interval: 0.01\nstrain_profile_interval: -1",
    ));
    check(
        &e,
        4,
        "strain_profile_interval",
        "an interval [s] > 0",
        "-1",
    );
    let e = err(&replace_line(
        3,
        "output_interval: 0.01\nstrain_stations: 1",
    ));
    check(&e, 4, "strain_stations", "at least 2 stations", "1");
}

#[test]
fn tolerance_checks() {
    let e = err(&replace_line(11, "  rtol: 0"));
    check(&e, 11, "integrator.rtol", "a tolerance > 0", "0");
    let e = err(&replace_line(12, "  atol: -1.0e-8"));
    check(&e, 12, "integrator.atol", "a tolerance > 0", "-1e-8");
    let e = err(&replace_line(12, "  atol: .nan"));
    check(&e, 12, "integrator.atol", "a tolerance > 0", "NaN");
    let e = err(&replace_line(12, "  atol: 1.0e-8\n  max_step: 0"));
    check(&e, 13, "integrator.max_step", "a step [s] > 0", "0");
}

#[test]
fn unknown_integrator_method() {
    let e = err(&replace_line(10, "  method: rk4"));
    assert!(matches!(e, ScenarioError::UnknownVariant { .. }), "{e:?}");
    check(
        &e,
        10,
        "integrator.method",
        "`bdf`, `esdirk34`, `tr_bdf2`, `trbdf2`, `tsit45`",
        "`rk4`",
    );
}

#[test]
fn unknown_jacobian() {
    let e = err(&replace_line(10, "  method: bdf\n  jacobian: sparse"));
    assert!(matches!(e, ScenarioError::UnknownVariant { .. }), "{e:?}");
    check(&e, 11, "integrator.jacobian", "`model` or `finite_difference`", "`sparse`");
}

#[test]
fn unknown_flex_init() {
    let e = err(&replace_line(
        6,
        "    elbow: { q: 0.5, s: 0.0 }\n  flex: bent",
    ));
    assert!(matches!(e, ScenarioError::UnknownVariant { .. }), "{e:?}");
    check(&e, 7, "initial_state.flex", "one of `zero`, `static`, `quasi_static`", "`bent`");
}

#[test]
fn unknown_fields() {
    let e = err(&replace_line(11, "  rtl: 1.0e-6"));
    assert!(matches!(e, ScenarioError::UnknownField { .. }), "{e:?}");
    check(
        &e,
        11,
        "integrator.rtl",
        "`method`, `rtol`, `atol`, `max_step`",
        "unknown field `rtl`",
    );
    let e = err(&replace_line(2, "duration: 1.0\ndurration: 2.0"));
    check(
        &e,
        3,
        "durration",
        "`duration`",
        "unknown field `durration`",
    );
    // An unknown excitation kind.
    let e = err(&replace_line(8, "  biceps: { ramp: { slope: 1 } }"));
    check(
        &e,
        8,
        "excitations.biceps.ramp",
        "`constant`, `step`, `table`, `sine`, `csv`",
        "unknown field `ramp`",
    );
    // An unknown key in a step.
    let e = err(&replace_line(
        8,
        "  biceps: { step: { value: 1.0, stop: 0.3 } }",
    ));
    check(
        &e,
        8,
        "excitations.biceps.step.stop",
        "`value`, `start`, `end`, `base`",
        "unknown field `stop`",
    );
}

#[test]
fn missing_fields() {
    let e = err(&GOOD.replace("duration: 1.0\n", ""));
    assert!(matches!(e, ScenarioError::MissingField { .. }), "{e:?}");
    check(&e, 1, "duration", "a value", "nothing");
    let e = err(&replace_line(
        8,
        "  biceps: { step: { start: 0.1, end: 0.3 } }",
    ));
    check(&e, 8, "excitations.biceps.step.value", "a value", "nothing");
    let e = err(&replace_line(8, "  biceps:\n    table:\n      t: [0, 1]"));
    check(&e, 9, "excitations.biceps.table.u", "a value", "nothing");
}

#[test]
fn wrong_types() {
    let e = err(&replace_line(2, "duration: three"));
    assert!(matches!(e, ScenarioError::WrongType { .. }), "{e:?}");
    check(&e, 2, "duration", "a number", "string \"three\"");
    let e = err(&replace_line(6, "    elbow: { q: [1], s: 0.0 }"));
    check(
        &e,
        6,
        "initial_state.joints.elbow.q",
        "a number",
        "sequence",
    );
    let e = err(&replace_line(8, "  biceps: 0.5"));
    check(&e, 8, "excitations.biceps", "an excitation mapping", "0.5");
    let e = err(&replace_line(
        3,
        "output_interval: 0.01\ngravity: [0, -9.81]",
    ));
    check(&e, 4, "gravity", "3", "length 2");
    let e = err(&replace_line(
        3,
        "output_interval: 0.01\nstrain_stations: 2.5",
    ));
    check(&e, 4, "strain_stations", "a non-negative integer", "2.5");
}

#[test]
fn non_finite_values() {
    let e = err(&replace_line(6, "    elbow: { q: .nan, s: 0.0 }"));
    check(
        &e,
        6,
        "initial_state.joints.elbow.q",
        "a finite number",
        "NaN",
    );
    let e = err(&replace_line(6, "    elbow: { q: 0.5, s: -.inf }"));
    check(
        &e,
        6,
        "initial_state.joints.elbow.s",
        "a finite number",
        "-inf",
    );
    let e = err(&replace_line(
        3,
        "output_interval: 0.01\ngravity: [0, .inf, 0]",
    ));
    check(&e, 4, "gravity[1]", "a finite number", "inf");
    let e = err(&replace_line(
        3,
        "output_interval: 0.01\nextra_joint_torques:\n  elbow: .nan",
    ));
    check(&e, 5, "extra_joint_torques.elbow", "a finite number", "NaN");
    let e = err(&replace_line(
        8,
        "  biceps: { sine: { amplitude: 0.5, frequency: .nan } }",
    ));
    check(
        &e,
        8,
        "excitations.biceps.sine.frequency",
        "a frequency [Hz] ≥ 0",
        "NaN",
    );
    let e = err(&replace_line(
        8,
        "  biceps: { step: { value: 1.0, start: .nan } }",
    ));
    check(
        &e,
        8,
        "excitations.biceps.step.start",
        "a finite number",
        "NaN",
    );
}

#[test]
fn excitation_checks() {
    let e = err(&replace_line(
        8,
        "  biceps: { step: { value: 1.0, start: 0.3, end: 0.1 } }",
    ));
    check(
        &e,
        8,
        "excitations.biceps.step.end",
        "a time > start (0.3)",
        "0.1",
    );
    let e = err(&replace_line(8, "  biceps: { step: { value: 1.5 } }"));
    check(
        &e,
        8,
        "excitations.biceps.step.value",
        "an excitation in [0, 1]",
        "1.5",
    );
    let e = err(&replace_line(8, "  biceps: { constant: -0.1 }"));
    check(
        &e,
        8,
        "excitations.biceps.constant",
        "an excitation in [0, 1]",
        "-0.1",
    );
    let e = err(&replace_line(
        8,
        "  biceps: { constant: 0.1, step: { value: 1 } }",
    ));
    check(
        &e,
        8,
        "excitations.biceps",
        "exactly one excitation kind",
        "constant and step",
    );
    let e = err(&replace_line(8, "  biceps: {}"));
    check(
        &e,
        8,
        "excitations.biceps",
        "exactly one excitation kind",
        "none",
    );
    let e = err(&replace_line(
        8,
        "  biceps: { sine: { amplitude: -0.5, frequency: 1 } }",
    ));
    check(
        &e,
        8,
        "excitations.biceps.sine.amplitude",
        "an amplitude ≥ 0",
        "-0.5",
    );
    // Tables: values outside [0, 1] are errors, not clamped.
    let e = err(&replace_line(
        8,
        "  biceps:\n    table:\n      t: [0, 0.1, 0.2]\n      u: [0, 1.2, 0]",
    ));
    check(
        &e,
        11,
        "excitations.biceps.table.u[1]",
        "an excitation in [0, 1]",
        "1.2",
    );
    let e = err(&replace_line(
        8,
        "  biceps: { table: { t: [0, 0.2, 0.1], u: [0, 1, 0] } }",
    ));
    check(
        &e,
        8,
        "excitations.biceps.table.t[2]",
        "a time > 0.2 (strictly increasing)",
        "0.1",
    );
    let e = err(&replace_line(8, "  biceps: { table: { t: [0], u: [0] } }"));
    check(
        &e,
        8,
        "excitations.biceps.table.t",
        "at least 2 points",
        "1",
    );
    let e = err(&replace_line(
        8,
        "  biceps: { table: { t: [0, 1], u: [0, 1, 0] } }",
    ));
    check(
        &e,
        8,
        "excitations.biceps.table.u",
        "as many values as t (2)",
        "3",
    );
    let e = err(&replace_line(
        8,
        "  biceps: { table: { t: [0, .inf], u: [0, 1] } }",
    ));
    check(
        &e,
        8,
        "excitations.biceps.table.t[1]",
        "a finite time",
        "inf",
    );
    let e = err(&replace_line(
        6,
        "    elbow: { q: 0.5 }\n  muscles:\n    biceps: { activation: 2 }",
    ));
    check(
        &e,
        8,
        "initial_state.muscles.biceps.activation",
        "an activation in [0, 1]",
        "2",
    );
}

#[test]
fn duplicate_names() {
    let e = err(&replace_line(
        8,
        "  biceps: { constant: 0.1 }\n  biceps: { constant: 0.2 }",
    ));
    assert!(matches!(e, ScenarioError::DuplicateKey { .. }), "{e:?}");
    check(
        &e,
        9,
        "excitations",
        "each name at most once",
        "`biceps` again",
    );
}

#[test]
fn yaml_syntax_error() {
    let e = err(&replace_line(6, "    elbow: { q: 0.5, s: 0.0 }}"));
    assert!(matches!(e, ScenarioError::Yaml { .. }), "{e:?}");
    let msg = e.to_string();
    eprintln!("{msg}");
    assert!(msg.starts_with(&format!("{NAME}:")), "{msg}");
    assert!(e.line().is_some(), "{msg}");
    assert!(
        msg.contains("expected well-formed YAML, found invalid YAML (did not find expected key"),
        "{msg}"
    );
    assert!(!msg.contains('?'), "{msg}");
    let e = err("model: [unclosed\n");
    eprintln!("{e}");
    assert!(e.line().is_some(), "{e}");
    let e = err("model: a\n\tduration: 1\n");
    eprintln!("{e}");
    assert!(matches!(e, ScenarioError::Yaml { .. }), "{e:?}");
    // An empty file and a non-mapping document.
    let e = err("");
    eprintln!("{e}");
    let e = err("- 1\n- 2\n");
    eprintln!("{e}");
    assert!(matches!(e, ScenarioError::WrongType { .. }), "{e:?}");
}

#[test]
fn missing_scenario_file() {
    let e = load(Path::new("/nonexistent/dir/s.yaml")).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }));
    let msg = e.to_string();
    assert!(
        msg.starts_with("/nonexistent/dir/s.yaml: expected a readable scenario file, found"),
        "{msg}"
    );
}
