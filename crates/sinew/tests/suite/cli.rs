//! End-to-end tests of the `sinew` command: the real binary, run as a user runs it.
//!
//! Every test asserts the exit status and, for errors, that stderr carries no
//! panic and names the file, the line (where there is one), the field and what
//! was expected / found. Bad inputs are small edited copies of the shipped
//! forearm model (both files copied into a temporary directory, then the copy
//! edited), so each test changes exactly one thing.
//!
//! All runs are short (the active scenario takes ~0.1 s in the optimized test
//! profile); the whole file runs in a few seconds.

use std::collections::BTreeMap;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

use tempfile::TempDir;

// ---------------------------------------------------------------- helpers

/// The workspace root (the tests run from `crates/sinew`).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("workspace root")
}

fn forearm_yaml() -> PathBuf {
    root().join("models/forearm/forearm.yaml")
}

fn forearm_urdf() -> PathBuf {
    root().join("models/forearm/forearm.urdf")
}

fn active_scenario() -> PathBuf {
    root().join("scenarios/forearm_active.yaml")
}

/// What one invocation of the binary did.
struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

/// Run `sinew <args>` from the workspace root.
fn sinew<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the sinew binary runs");
    Run {
        code: out.status.code(),
        stdout: String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        stderr: String::from_utf8(out.stderr).expect("stderr is UTF-8"),
    }
}

/// Exit 0, nothing on stderr.
fn assert_success(r: &Run) {
    assert_eq!(r.code, Some(0), "expected success\nstdout:\n{}\nstderr:\n{}", r.stdout, r.stderr);
    assert!(!r.stderr.contains("panicked"), "panic:\n{}", r.stderr);
    assert!(r.stderr.is_empty(), "unexpected stderr:\n{}", r.stderr);
}

/// Exit 1 (the runner's failure code, not a panic's 101 or a signal), one
/// `error: ` message, no panic; and stderr contains every `needle`.
fn assert_error(r: &Run, needles: &[&str]) {
    assert_eq!(r.code, Some(1), "expected exit status 1\nstdout:\n{}\nstderr:\n{}", r.stdout, r.stderr);
    assert!(!r.stderr.contains("panicked"), "panic:\n{}", r.stderr);
    assert!(r.stderr.starts_with("error: "), "stderr should start with `error: `:\n{}", r.stderr);
    for n in needles {
        assert!(r.stderr.contains(n), "stderr should contain {n:?}:\n{}", r.stderr);
    }
}

/// 1-based number of the only line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    let hits: Vec<usize> = text.lines().enumerate().filter(|(_, l)| l.contains(needle)).map(|(i, _)| i + 1).collect();
    assert_eq!(hits.len(), 1, "{needle:?} should occur on exactly one line, found lines {hits:?}");
    hits[0]
}

/// Replace the single occurrence of `old` in `text` by `new`.
fn edit(text: &str, old: &str, new: &str) -> String {
    assert_eq!(text.matches(old).count(), 1, "{old:?} should occur exactly once in the file being edited");
    text.replacen(old, new, 1)
}

/// A copy of the forearm model (YAML + URDF) in a temporary directory, edited.
struct BadModel {
    _dir: TempDir,
    yaml: PathBuf,
    urdf: PathBuf,
    yaml_text: String,
    urdf_text: String,
}

impl BadModel {
    fn new(yaml_edits: &[(&str, &str)], urdf_edits: &[(&str, &str)]) -> BadModel {
        let dir = tempfile::tempdir().expect("tempdir");
        let mut yaml_text = std::fs::read_to_string(forearm_yaml()).expect("forearm.yaml");
        let mut urdf_text = std::fs::read_to_string(forearm_urdf()).expect("forearm.urdf");
        for (old, new) in yaml_edits {
            yaml_text = edit(&yaml_text, old, new);
        }
        for (old, new) in urdf_edits {
            urdf_text = edit(&urdf_text, old, new);
        }
        let yaml = dir.path().join("forearm.yaml");
        let urdf = dir.path().join("forearm.urdf");
        std::fs::write(&yaml, &yaml_text).expect("write yaml");
        std::fs::write(&urdf, &urdf_text).expect("write urdf");
        BadModel { _dir: dir, yaml, urdf, yaml_text, urdf_text }
    }

    fn check(&self) -> Run {
        sinew([OsStr::new("check"), self.yaml.as_os_str()])
    }

    /// `<yaml path>:<line of needle>:`
    fn yaml_at(&self, needle: &str) -> String {
        format!("{}:{}:", self.yaml.display(), line_of(&self.yaml_text, needle))
    }

    /// `<urdf path>:<line of needle>:`
    fn urdf_at(&self, needle: &str) -> String {
        format!("{}:{}:", self.urdf.display(), line_of(&self.urdf_text, needle))
    }
}

/// A rigid `hand` link hung from the forearm's tip by a fixed joint; `inertial`
/// is its `<mass>` and `<inertia>` elements. Only non-flexible links have their
/// URDF mass and inertia checked, so the bad values go on this link.
fn with_hand(inertial: &str) -> String {
    format!(
        r#"  <link name="hand">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      {inertial}
    </inertial>
  </link>
  <joint name="wrist" type="fixed">
    <origin xyz="0 0 -0.27" rpy="0 0 0"/>
    <parent link="forearm"/>
    <child link="hand"/>
  </joint>
</robot>"#
    )
}

/// The number on the only non-comment line `key: <number>` of a YAML text
/// (leading `- ` and trailing comments ignored). Deliberately naive: the
/// modal bound test reads the model's numbers without going through sinew.
fn yaml_number(text: &str, key: &str) -> f64 {
    let prefix = format!("{key}:");
    let values: Vec<f64> = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .map(|l| l.strip_prefix("- ").unwrap_or(l).trim())
        .filter_map(|l| l.strip_prefix(&prefix))
        .map(|v| v.trim().parse::<f64>().unwrap_or_else(|e| panic!("{key}: {v:?} is not a number: {e}")))
        .collect();
    assert_eq!(values.len(), 1, "`{key}:` should occur once in the model YAML, found {values:?}");
    values[0]
}

/// Output files of a run directory: name → bytes.
fn dir_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .expect("output dir")
        .map(|e| {
            let e = e.expect("dir entry");
            (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).expect("read output"))
        })
        .collect()
}

fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: not JSON: {e}", path.display()))
}

/// `timeseries.csv` as header + rows of numbers.
fn read_timeseries(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().expect("header").split(',').map(str::to_string).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap_or_else(|e| panic!("{v:?}: {e}"))).collect())
        .collect();
    for r in &rows {
        assert_eq!(r.len(), header.len(), "every row has one value per column");
    }
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap_or_else(|| panic!("column {name} missing from {header:?}"))
}

/// Write `text` as `name` in `dir`, with `{MODEL}` replaced by the real forearm model's absolute path.
fn scenario_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    let model = forearm_yaml();
    std::fs::write(&p, text.replace("{MODEL}", &model.display().to_string())).expect("write scenario");
    p
}

// ---------------------------------------------------------------- sinew check

#[test]
fn check_forearm_describes_joints_link_and_muscles() {
    let r = sinew(["check", "models/forearm/forearm.yaml"]);
    assert_success(&r);
    for needle in [
        "model `forearm` OK (models/forearm/forearm.yaml)",
        "joint elbow (revolute): upper_arm -> forearm, limits [0, 2.26893]",
        "joint forearm.tip (fixed): forearm -> forearm.tip",
        "flexible link forearm: L = 0.27 m, 1 Hermite element(s)",
        "muscle biceps: F_o = 624.3 N",
        "muscle brachialis: F_o = 987.26 N",
        "muscle triceps: F_o = 798.52 N",
        "3 muscles",
    ] {
        assert!(r.stdout.contains(needle), "stdout should contain {needle:?}:\n{}", r.stdout);
    }
}

#[test]
fn check_rejects_malformed_yaml() {
    let m = BadModel::new(&[("urdf: forearm.urdf", "urdf: forearm.urdf: extra")], &[]);
    let r = m.check();
    assert_error(&r, &[&m.yaml_at("urdf: forearm.urdf: extra"), "mapping values are not allowed"]);
}

#[test]
fn check_rejects_malformed_xml() {
    // `<child ...>` left open: the parser meets `</joint>` first.
    let m = BadModel::new(&[], &[(r#"<child link="forearm"/>"#, r#"<child link="forearm">"#)]);
    let r = m.check();
    let open = line_of(&m.urdf_text, r#"<child link="forearm">"#);
    assert_error(
        &r,
        &[
            &m.urdf_at("</joint>"),
            "expected well-formed URDF XML",
            "found `</joint>`",
            &format!("`<child>` of line {open}"),
        ],
    );
}

#[test]
fn check_rejects_unknown_field() {
    let m = BadModel::new(&[("    elements: 1 ", "    colour: red\n    elements: 1 ")], &[]);
    let r = m.check();
    assert_error(
        &r,
        &[
            &m.yaml_at("colour: red"),
            "flexible_links[0].colour",
            "unknown field `colour`",
            "expected one of",
            "`youngs_modulus`",
        ],
    );
}

#[test]
fn check_rejects_missing_field() {
    let m = BadModel::new(&[("    youngs_modulus: 17.0e9", "    # (removed) youngs_modulus: 17.0e9")], &[]);
    let r = m.check();
    // Reported at the start of the mapping that lacks the field.
    assert_error(
        &r,
        &[&m.yaml_at("- link: forearm"), "flexible_links[0]", "required field `youngs_modulus`", "found none"],
    );
}

#[test]
fn check_rejects_wrong_type() {
    let m = BadModel::new(&[("youngs_modulus: 17.0e9", "youngs_modulus: stiff")], &[]);
    let r = m.check();
    assert_error(
        &r,
        &[&m.yaml_at("youngs_modulus: stiff"), "flexible_links[0].youngs_modulus", "string \"stiff\"", "expected f64"],
    );
}

#[test]
fn check_rejects_zero_link_mass() {
    // The forearm is flexible; its URDF mass matters when it supplies the default mass_per_length.
    let m = BadModel::new(
        &[("    mass_per_length: 5.6826", "    # (removed) mass_per_length: 5.6826")],
        &[(r#"<mass value="1.534315"/>"#, r#"<mass value="0"/>"#)],
    );
    let r = m.check();
    assert_error(
        &r,
        &[
            &m.urdf_at(r#"<mass value="0"/>"#),
            "link[forearm].inertial.mass",
            "expected a finite number > 0 [kg]",
            "found 0",
        ],
    );
}

#[test]
fn check_rejects_negative_link_mass() {
    let hand = with_hand(
        r#"<mass value="-0.4"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/>"#,
    );
    let m = BadModel::new(&[], &[("</robot>", &hand)]);
    let r = m.check();
    assert_error(
        &r,
        &[
            &m.urdf_at(r#"<mass value="-0.4"/>"#),
            "link[hand].inertial.mass",
            "expected a finite number > 0 [kg]",
            "found -0.4",
        ],
    );
}

#[test]
fn check_rejects_inertia_not_positive_definite() {
    // Positive diagonal, but the off-diagonal makes it indefinite (principal moments -0.001, 0.001, 0.003).
    let hand = with_hand(
        r#"<mass value="0.4"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0.002" ixz="0" iyz="0"/>"#,
    );
    let m = BadModel::new(&[], &[("</robot>", &hand)]);
    let r = m.check();
    assert_error(
        &r,
        &[
            &m.urdf_at(r#"ixy="0.002""#),
            "link[hand].inertial.inertia",
            "expected a positive definite inertia tensor",
            "found ixx=0.001 iyy=0.001 izz=0.001 ixy=0.002",
        ],
    );
}

#[test]
fn check_rejects_muscle_on_missing_joint() {
    let m =
        BadModel::new(&[("{ joint: elbow, pigeon_mm_deg: [14.660", "{ joint: shoulder, pigeon_mm_deg: [14.660")], &[]);
    let r = m.check();
    assert_error(
        &r,
        &[
            &m.yaml_at("joint: shoulder"),
            "muscles[0].path.moment_arms[0].joint",
            "expected the name of a moving URDF joint (one of: elbow)",
            "found \"shoulder\"",
        ],
    );
}

#[test]
fn check_rejects_zero_youngs_modulus() {
    let m = BadModel::new(&[("youngs_modulus: 17.0e9", "youngs_modulus: 0")], &[]);
    let r = m.check();
    assert_error(
        &r,
        &[
            &m.yaml_at("youngs_modulus: 0"),
            "flexible_links[0].youngs_modulus",
            "expected a finite number > 0 [Pa]",
            "found 0",
        ],
    );
}

#[test]
fn check_rejects_negative_youngs_modulus() {
    let m = BadModel::new(&[("youngs_modulus: 17.0e9", "youngs_modulus: -17.0e9")], &[]);
    let r = m.check();
    assert_error(
        &r,
        &[
            &m.yaml_at("youngs_modulus: -17.0e9"),
            "flexible_links[0].youngs_modulus",
            "expected a finite number > 0 [Pa]",
            "found -17000000000",
        ],
    );
}

#[test]
fn check_rejects_nan() {
    let m = BadModel::new(&[("second_moment_of_area: 2.6e-9", "second_moment_of_area: .nan")], &[]);
    let r = m.check();
    assert_error(
        &r,
        &[
            &m.yaml_at("second_moment_of_area: .nan"),
            "flexible_links[0].second_moment_of_area",
            "expected a finite number > 0",
            "found NaN",
        ],
    );
}

#[test]
fn check_rejects_missing_urdf() {
    let m = BadModel::new(&[("urdf: forearm.urdf", "urdf: nothere.urdf")], &[]);
    let r = m.check();
    let resolved = m.yaml.parent().unwrap().join("nothere.urdf");
    assert_error(
        &r,
        &[
            &m.yaml_at("urdf: nothere.urdf"),
            "urdf: expected a readable UTF-8 file",
            "found \"nothere.urdf\"",
            &resolved.display().to_string(),
            "No such file",
        ],
    );
}

#[test]
fn check_rejects_missing_model_file() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no_such_model.yaml");
    let r = sinew([OsStr::new("check"), missing.as_os_str()]);
    assert_error(&r, &[&missing.display().to_string(), "expected a readable UTF-8 file", "No such file"]);
}

// ---------------------------------------------------------------- sinew modes

#[test]
fn modes_text_lists_two_frequencies() {
    let r = sinew(["modes", "models/forearm/forearm.yaml"]);
    assert_success(&r);
    // Rows: mode number, frequency [Hz], omega [rad/s].
    let rows: Vec<(f64, f64)> = r
        .stdout
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.len() == 3 && w[0].parse::<usize>().is_ok()).then(|| (w[1].parse().unwrap(), w[2].parse().unwrap()))
        })
        .collect();
    assert_eq!(rows.len(), 2, "two modes (one Hermite element = 2 flex coordinates):\n{}", r.stdout);
    assert!(rows[0].0 > 0.0 && rows[0].0 < rows[1].0, "ascending, positive: {rows:?}");
    for (f, w) in &rows {
        assert!((w / (2.0 * std::f64::consts::PI) - f).abs() < 1e-3 * f, "omega = 2 pi f: {rows:?}");
    }
}

#[test]
fn modes_json_first_frequency_within_independent_bounds() {
    let r = sinew(["modes", "models/forearm/forearm.yaml", "--json"]);
    assert_success(&r);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).expect("--json prints JSON");
    let f: Vec<f64> =
        v["frequencies_hz"].as_array().expect("frequencies_hz").iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(f.len(), 2, "{f:?}");
    assert!((3.0..5.0).contains(&f[0]), "first bending mode ≈ 4 Hz with the 10 kg load: {f:?}");
    assert!(f[1] > f[0]);
    assert_eq!(v["coordinates"], serde_json::json!(["forearm.flex1", "forearm.flex2"]));

    // Independent bounds, numbers read from the model YAML (not through sinew).
    //
    // Discrete model: K x = ω² M x on the tip node's (w, θ) of the one clamped
    // Hermite element, joints locked. K is the element stiffness; M is the
    // beam's consistent mass plus the tip body (point mass M on w, rotary
    // inertia J about the tip point on θ).
    //
    // Upper bound (Rayleigh / Courant–Fischer: adding positive semidefinite
    // mass can only lower every eigenvalue). The cubic Hermite element holds
    // the exact static shape of a tip-loaded cantilever, so with the point mass
    // M alone the discrete model has exactly the massless-beam value
    // ω² = 3EI/(M L³). The beam's own mass and J only add mass, hence
    //   f1 < sqrt(3EI/(M L³))/(2π).
    //
    // Lower bound (Dunkerley): the 1/ω_i² are the eigenvalues of K⁻¹M, all ≥ 0,
    // so 1/ω1² ≤ tr(K⁻¹M), and the trace is additive over the mass terms:
    //   point mass at the tip:  M · L³/(3EI)         (tip deflection flexibility)
    //   tip rotary inertia:     J · L/EI             (tip rotation flexibility)
    //   beam consistent mass:   (408/5040) m_b L³/EI (m_b = ρL; the Hermite mass
    //                           matrix ρL/420 [[156, −22L], [−22L, 4L²]] against
    //                           K⁻¹ = L/(12EI) [[4L², 6L], [6L, 12]]).
    // Putting the beam's whole mass at the tip instead costs m_b L³/(3EI), more
    // than the beam term by (1/3 − 408/5040) m_b L³/EI, which covers the J term
    // whenever J ≤ (1/3 − 408/5040) m_b L² (0.028 kg m² for the forearm, J = 0.01).
    // Then f1 > sqrt(3EI/((M + m_b) L³))/(2π), the "full beam mass at the tip"
    // bound; the Dunkerley value itself is sharper and is checked as well.
    let yaml = std::fs::read_to_string(forearm_yaml()).unwrap();
    let e = yaml_number(&yaml, "youngs_modulus");
    let i = yaml_number(&yaml, "second_moment_of_area");
    let l = yaml_number(&yaml, "length");
    let rho = yaml_number(&yaml, "mass_per_length");
    let m_tip = yaml_number(&yaml, "mass"); // only the tip body gives `mass:`
    let j_tip = yaml_number(&yaml, "inertia");
    assert_eq!(yaml_number(&yaml, "elements"), 1.0, "the bounds are derived for one element");
    let two_pi = 2.0 * std::f64::consts::PI;
    let ei = e * i;
    let m_b = rho * l;
    let k = 3.0 * ei / l.powi(3);
    let upper = (k / m_tip).sqrt() / two_pi;
    let lower = (k / (m_tip + m_b)).sqrt() / two_pi;
    let dunkerley = 1.0
        / (two_pi * (m_tip * l.powi(3) / (3.0 * ei) + 408.0 / 5040.0 * m_b * l.powi(3) / ei + j_tip * l / ei).sqrt());
    assert!(j_tip <= (1.0 / 3.0 - 408.0 / 5040.0) * m_b * l * l, "J small enough for the full-mass bound");
    assert!(dunkerley > lower, "Dunkerley {dunkerley} is the sharper lower bound than {lower}");
    assert!(f[0] < upper, "f1 = {} Hz should be below the massless-beam value {upper} Hz", f[0]);
    assert!(f[0] > lower, "f1 = {} Hz should be above the full-mass-at-tip value {lower} Hz", f[0]);
    assert!(f[0] > dunkerley, "f1 = {} Hz should be above the Dunkerley bound {dunkerley} Hz", f[0]);
}

// ---------------------------------------------------------------- sinew run

const PNGS: [&str; 3] = ["joint_angles.png", "tip_deflection.png", "strain_profiles.png"];

fn run_active(out: &Path) -> Run {
    sinew([
        OsStr::new("run"),
        active_scenario().as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--quiet"),
    ])
}

#[test]
fn run_active_writes_all_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("active");
    let r = run_active(&out);
    assert_success(&r);
    assert!(r.stdout.starts_with("completed: simulated 1.500 s"), "{}", r.stdout);

    // timeseries.csv
    let (header, rows) = read_timeseries(&out.join("timeseries.csv"));
    assert!(header.join(",").starts_with("time,elbow.q,"), "{header:?}");
    for c in
        ["forearm.max_strain", "biceps.tendon_force", "biceps.tendon_strain", "elbow.torque", "forearm.tip_deflection"]
    {
        column(&header, c);
    }
    assert_eq!(rows.len(), 1501, "t = 0, 0.001, …, 1.5");
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[1500][0], 1.5);
    // The link's constants, from the model.
    let yaml = std::fs::read_to_string(forearm_yaml()).unwrap();
    let (e_mod, c, length) =
        (yaml_number(&yaml, "youngs_modulus"), yaml_number(&yaml, "surface_distance"), yaml_number(&yaml, "length"));
    let max_strain = column(&header, "forearm.max_strain");
    let max_stress = column(&header, "forearm.max_stress");
    for r in &rows {
        assert!(r.iter().all(|v| v.is_finite()));
        assert!(r[max_strain] >= 0.0, "max_strain is a magnitude");
        assert!(
            (r[max_stress] - e_mod * r[max_strain]).abs() <= 1e-9 * r[max_stress].abs() + 1e-6,
            "max_stress = E max_strain"
        );
    }

    // strain_profiles.csv: the displacement-based strain is −c w'', its stress
    // E ε; the timeseries' max_strain is its largest |ε| over the link (for
    // one element at a node, and both nodes are stations). The recovered
    // strains: ε₁ ≥ ε₂ at every station, and the timeseries' interval peaks
    // at a profile row are at least the profile's own extremes.
    let sp = std::fs::read_to_string(out.join("strain_profiles.csv")).unwrap();
    let mut lines = sp.lines();
    assert_eq!(
        lines.next(),
        Some("time,link,x,curvature,curvature_strain,curvature_stress,surface_strain,axial_force,shear_force_b,shear_force_n,torque,bending_moment_b,bending_moment_n,max_principal_strain,max_principal_angle,min_principal_strain,min_principal_angle,von_mises_stress,von_mises_angle")
    );
    let mut by_time: BTreeMap<u64, (f64, f64)> = BTreeMap::new();
    let mut n = 0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 19, "{line}");
        assert_eq!(f[1], "forearm");
        let v: Vec<f64> = f.iter().enumerate().filter(|(i, _)| *i != 1).map(|(_, v)| v.parse::<f64>().unwrap()).collect();
        let [t, x, kappa, eps, sigma] = [v[0], v[1], v[2], v[3], v[4]];
        let (e1, e2) = (v[12], v[14]);
        assert!((0.0..=length).contains(&x));
        assert!((eps + c * kappa).abs() <= 1e-12 * eps.abs().max(1e-30), "strain = -c curvature: {line}");
        assert!((sigma - e_mod * eps).abs() <= 1e-9 * sigma.abs() + 1e-6, "stress = E strain: {line}");
        assert!(e1 >= e2, "ε₁ ≥ ε₂: {line}");
        let m = by_time.entry((t * 1e6).round() as u64).or_insert((0.0, f64::NEG_INFINITY));
        m.0 = m.0.max(eps.abs());
        m.1 = m.1.max(e1);
        n += 1;
    }
    assert_eq!(n, 151 * 21, "every 10th output row (default), 21 stations (default)");
    let time = column(&header, "time");
    let e1_col = column(&header, "forearm.max_principal_strain");
    for r in rows.iter().step_by(10) {
        let (m, e1) = by_time[&((r[time] * 1e6).round() as u64)];
        assert!(
            (m - r[max_strain]).abs() <= 1e-12 * m.max(1e-30),
            "max_strain at t = {}: {m} vs {}",
            r[time],
            r[max_strain]
        );
        assert!(r[e1_col] >= e1, "interval peak ε₁ at t = {}: {} below the profile's {e1}", r[time], r[e1_col]);
    }

    // summary.json
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["status"], "completed");
    assert_eq!(s["error"], serde_json::Value::Null);
    assert_eq!(s["end_time"], 1.5);
    assert!(s["integrator"]["stats"]["accepted_steps"].as_u64().unwrap() > 0, "{}", s["integrator"]);
    assert_eq!(s["integrator"]["method"], "bdf");
    assert_eq!(s["peak_strain"][0]["link"], "forearm");

    // energy_split: recomputed here from the energy columns of timeseries.csv (trapezoids
    // between rows, maxima over rows). The CSV holds each f64 exactly (shortest round-trip
    // form), so the only difference allowed is summation order: 1e-12 relative.
    let e = &s["energy_split"];
    let (bone, tendon, fiber) = (
        column(&header, "energy.bone_strain"),
        column(&header, "energy.tendon"),
        column(&header, "energy.fiber"),
    );
    let (mut ib, mut im) = (0.0, 0.0);
    for w in rows.windows(2) {
        let dt = w[1][time] - w[0][time];
        ib += 0.5 * dt * (w[0][bone] + w[1][bone]);
        im += 0.5 * dt * (w[0][tendon] + w[0][fiber] + w[1][tendon] + w[1][fiber]);
    }
    let near = |key: &str, want: f64| {
        let got = e[key].as_f64().unwrap_or_else(|| panic!("energy_split.{key}: {e}"));
        assert!((got - want).abs() <= 1e-12 * want.abs(), "energy_split.{key}: {got} vs {want}");
    };
    near("integral_bone", ib);
    near("integral_musculotendon", im);
    near("bone_share_of_integral", ib / (ib + im));
    let peak = |c: usize| rows.iter().map(|r| r[c]).fold(0.0, f64::max);
    near("peak_bone", peak(bone));
    near("peak_tendon", peak(tendon));
    near("peak_fiber", peak(fiber));
    let last = &rows[rows.len() - 1];
    near("bone", last[bone]);
    near("bone_share", last[bone] / (last[bone] + last[tendon] + last[fiber]));
    assert!(ib > 0.0 && im > ib, "the musculotendon units hold most of the elastic energy: {e}");

    // PNGs
    for png in PNGS {
        let bytes = std::fs::read(out.join(png)).unwrap_or_else(|e| panic!("{png}: {e}"));
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.len() > 1000, "{png} is a PNG");
    }
}

#[test]
fn run_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    assert_success(&run_active(&a));
    assert_success(&run_active(&b));
    let (fa, fb) = (dir_files(&a), dir_files(&b));
    assert_eq!(fa.keys().collect::<Vec<_>>(), fb.keys().collect::<Vec<_>>(), "same files");
    for name in ["timeseries.csv", "strain_profiles.csv", "summary.json"].into_iter().chain(PNGS) {
        assert!(fa.contains_key(name), "{name} written");
    }
    for (name, bytes) in &fa {
        if name == "summary.json" {
            continue;
        }
        assert!(bytes == &fb[name], "{name} differs between two identical runs");
    }
    let strip = |p: &Path| {
        let mut v = read_json(p);
        let o = v.as_object_mut().expect("summary is an object");
        for timing in ["wall_time", "real_time_factor", "integration_wall_time", "integration_real_time_factor", "output_wall_time"] {
            assert!(o.remove(timing).is_some(), "{timing} in summary.json");
        }
        v
    };
    assert_eq!(strip(&a.join("summary.json")), strip(&b.join("summary.json")), "summary.json beyond the timing fields");
}

#[test]
fn run_rejects_unknown_muscle() {
    let dir = tempfile::tempdir().unwrap();
    let text = "model: {MODEL}\nduration: 0.1\noutput_interval: 0.001\nexcitations:\n  biceps: { constant: 0.5 }\n  deltoid: { constant: 1.0 }\n";
    let s = scenario_file(dir.path(), "unknown_muscle.yaml", text);
    let out = dir.path().join("out");
    let r = sinew([OsStr::new("run"), s.as_os_str(), OsStr::new("--out"), out.as_os_str(), OsStr::new("--quiet")]);
    assert_error(
        &r,
        &[
            &format!("{}:{}: excitations.deltoid:", s.display(), line_of(text, "deltoid")),
            "expected the name of a muscle of model `forearm` (one of: biceps, brachialis, triceps)",
            "found `deltoid`",
        ],
    );
    assert!(!out.exists(), "names are checked before anything is written");
}

#[test]
fn run_rejects_missing_scenario_file() {
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path().join("no_such_scenario.yaml");
    let out = dir.path().join("out");
    let r = sinew([OsStr::new("run"), s.as_os_str(), OsStr::new("--out"), out.as_os_str(), OsStr::new("--quiet")]);
    assert_error(&r, &[&s.display().to_string(), "expected a readable scenario file", "No such file"]);
    assert!(!out.exists());
}

#[test]
fn run_rejects_negative_duration() {
    let dir = tempfile::tempdir().unwrap();
    let text = "model: {MODEL}\nduration: -1\noutput_interval: 0.001\n";
    let s = scenario_file(dir.path(), "negative_duration.yaml", text);
    let out = dir.path().join("out");
    let r = sinew([OsStr::new("run"), s.as_os_str(), OsStr::new("--out"), out.as_os_str(), OsStr::new("--quiet")]);
    assert_error(
        &r,
        &[
            &format!("{}:{}: duration:", s.display(), line_of(text, "duration")),
            "expected a duration [s] > 0",
            "found -1",
        ],
    );
    assert!(!out.exists());
}

#[test]
fn run_rejects_missing_model_file() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("no_such_model.yaml");
    let text = format!("model: {}\nduration: 0.1\noutput_interval: 0.001\n", model.display());
    let s = dir.path().join("missing_model.yaml");
    std::fs::write(&s, &text).unwrap();
    let out = dir.path().join("out");
    let r = sinew([OsStr::new("run"), s.as_os_str(), OsStr::new("--out"), out.as_os_str(), OsStr::new("--quiet")]);
    assert_error(
        &r,
        &[
            &format!("{}:1: model:", s.display()),
            &model.display().to_string(),
            "expected a readable UTF-8 file",
            "No such file",
        ],
    );
    assert!(!out.exists());
}

/// A provoked integration failure. Huge initial speeds (1e6 rad/s) and torques
/// (up to 1e9 N m) do not make this model fail: the passive elbow moment is an
/// exponential wall and the run completes (torques ≥ 1e10 N m fail at t = 0
/// with an unnamed step-size underflow). What fails reliably is an explicit
/// method with tolerances loose enough (rtol = atol = 1) to step past its
/// stability limit on this stiff system: the state blows up within a few tens
/// of milliseconds and a muscle fiber's projected length goes negative, which
/// the muscle model refuses ("fiber collapsed"), naming the muscle.
#[test]
fn run_reports_integration_failure_and_keeps_partial_results() {
    let dir = tempfile::tempdir().unwrap();
    // The explicit method at the loosest tolerances allowed, the forearm
    // flung at 1000 rad/s (the fastest initial speed allowed): the biceps fiber
    // collapses within some 20 ms.
    let text = "model: {MODEL}\nduration: 1.0\noutput_interval: 0.001\n\
                excitations: { biceps: { constant: 1.0 } }\n\
                initial_state: { joints: { elbow: { q: 0.5, s: 1000 } } }\n\
                integrator: { method: tsit45, rtol: 0.1, atol: 0.01 }\n";
    let s = scenario_file(dir.path(), "unstable.yaml", text);
    let out = dir.path().join("out");
    let r = sinew([OsStr::new("run"), s.as_os_str(), OsStr::new("--out"), out.as_os_str(), OsStr::new("--quiet")]);
    assert_error(&r, &["integration failed at t = ", &format!("(results up to the failure are in {})", out.display())]);

    // The time, and what failed: a muscle of the model or a named state component.
    let after = r.stderr.split("integration failed at t = ").nth(1).unwrap();
    let t_fail: f64 = after.split(" s").next().unwrap().parse().expect("a time in seconds");
    assert!(t_fail > 0.0 && t_fail < 1.0, "failure time {t_fail}");
    let names_culprit = ["biceps", "brachialis", "triceps"].iter().any(|m| r.stderr.contains(&format!("muscle `{m}`")))
        || r.stderr.contains("in state component `");
    assert!(names_culprit, "stderr should name a muscle or state component:\n{}", r.stderr);

    // The rows before the failure are kept.
    let (header, rows) = read_timeseries(&out.join("timeseries.csv"));
    assert!(header.join(",").starts_with("time,elbow.q,"));
    assert!(rows.len() >= 2, "some rows before the failure, found {}", rows.len());
    for (k, row) in rows.iter().enumerate() {
        assert!((row[0] - k as f64 * 0.001).abs() < 1e-12, "row {k} at t = {}", row[0]);
        assert!(row[0] <= t_fail);
    }
    assert!(out.join("strain_profiles.csv").exists());

    // summary.json says so.
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "failed");
    assert_eq!(summary["end_time"].as_f64().unwrap(), rows.last().unwrap()[0], "end_time = last row written");
    let error = summary["error"].as_str().expect("error message in the summary");
    assert_eq!(r.stderr.trim_end(), format!("error: {error}"), "summary and stderr give the same message");
}
