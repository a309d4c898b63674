//! # sinew-model
//!
//! Loads a sinew model — a URDF (links, joints, inertia, collision geometry)
//! plus a YAML file that names it and adds what URDF cannot say (flexible
//! links, tip bodies, muscles, passive joint moments, the joint-limit law,
//! gravity, joints that move as OpenSim CustomJoints and coupled
//! coordinates) — and compiles both into an
//! immutable, validated [`Model`].
//!
//! ```no_run
//! let model = sinew_model::load(std::path::Path::new("models/forearm/forearm.yaml"))?;
//! assert_eq!(model.joint_id("elbow"), Some(0));
//! # Ok::<(), sinew_model::ModelError>(())
//! ```
//!
//! The YAML format is documented in `docs/model-format.md` and in [`spec`].
//! Errors ([`ModelError`]) name the file, line, field path, what was expected
//! and what was found; loading never panics.
#![warn(missing_docs)]

mod compile;
mod custom;
pub mod error;
pub mod limits;
mod locate;
pub mod model;
mod opensim_muscle;
mod paths;
mod section;
pub mod spec;
mod urdf;

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

pub use error::{Location, ModelError};
pub use model::*;
pub use sinew_function::Function;
pub use spec::ModelSpec;

use locate::{FieldPath, yaml_line};

/// Gravity used when the YAML gives none [m/s²], world frame (z up).
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// Text of the YAML file with its name, for locating errors.
pub(crate) struct Ctx<'a> {
    pub text: &'a str,
    pub file: &'a Path,
}

impl Ctx<'_> {
    /// Location of a YAML field path (by a scan of the text).
    pub(crate) fn at(&self, path: &FieldPath) -> Location {
        Location { file: self.file.to_path_buf(), line: yaml_line(self.text, path) }
    }
    /// An `Invalid` error at a YAML field.
    pub(crate) fn invalid(&self, path: &FieldPath, expected: impl Into<String>, found: impl Into<String>) -> ModelError {
        ModelError::Invalid { at: self.at(path), field: path.to_string(), expected: expected.into(), found: found.into() }
    }
}

/// Parses a model YAML text into its [`ModelSpec`] (no validation beyond the
/// format: types, required and unknown fields). `yaml_name` is used in errors.
pub fn parse_spec(yaml: &str, yaml_name: &Path) -> Result<ModelSpec, ModelError> {
    // Limits first: the YAML parser recurses per nesting level.
    sinew_input::check_size(yaml.len() as u64)
        .and_then(|()| sinew_input::yaml_depth(yaml).map(|_| ()))
        .map_err(|e| limit_error(yaml_name, e))?;
    let de = serde_yaml::Deserializer::from_str(yaml);
    serde_path_to_error::deserialize::<_, ModelSpec>(de).map_err(|e| {
        let path = FieldPath::from_serde(e.path());
        let inner = e.inner();
        let line = inner.location().map(|l| l.line()).or_else(|| if path.0.is_empty() { None } else { yaml_line(yaml, &path) });
        let field = if path.0.is_empty() { "<root>".to_string() } else { path.to_string() };
        ModelError::Yaml {
            at: Location { file: yaml_name.to_path_buf(), line },
            field,
            message: clean_yaml_message(&inner.to_string()),
        }
    })
}

/// A number for a message: as Rust writes it, but in exponent form when it
/// would take more than 16 digits (`1e300`, not three hundred zeros).
pub(crate) fn num(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && a != 0.0 && !(1e-12..1e16).contains(&a) { format!("{x:e}") } else { x.to_string() }
}

/// The error for a file beyond a size or nesting limit of `sinew_input`.
pub(crate) fn limit_error(file: &Path, e: sinew_input::Excess) -> ModelError {
    ModelError::Invalid {
        at: Location { file: file.to_path_buf(), line: e.line },
        field: "<file>".into(),
        expected: e.expected,
        found: e.found,
    }
}

/// Reads a model file (at most `sinew_input::MAX_FILE_BYTES`); `at`, `field`
/// and `found` describe where it was named, for the error.
fn read_file(path: &Path, at: Location, field: &str, found: String) -> Result<String, ModelError> {
    match sinew_input::read_to_string(path) {
        Ok(text) => Ok(text),
        Err(sinew_input::ReadError::Io(source)) => Err(ModelError::Io { at, field: field.into(), found, source }),
        Err(sinew_input::ReadError::TooLarge(e)) => Err(ModelError::Invalid { at, field: field.into(), expected: e.expected, found: format!("{found}: {}", e.found) }),
    }
}

/// Strips serde_yaml's own path prefix and ` at line L column C` suffix (the
/// error carries both separately), and words `missing field` as expected/found.
fn clean_yaml_message(msg: &str) -> String {
    let mut m = msg.trim().to_string();
    if let Some(i) = m.rfind(" at line ")
        && m[i..].contains(" column ")
    {
        let tail = &m[i + " at line ".len()..];
        if tail.split(" column ").all(|p| p.chars().take_while(|c| c.is_ascii_digit()).count() > 0) {
            // keep any text after the position (e.g. ", while parsing a flow node")
            let after = tail
                .split_once(" column ")
                .map(|(_, c)| c.trim_start_matches(|c: char| c.is_ascii_digit()))
                .unwrap_or("");
            m = format!("{}{}", &m[..i], after);
        }
    }
    if let Some((head, rest)) = m.split_once(": ")
        && !head.is_empty()
        && !head.contains(char::is_whitespace)
    {
        m = rest.to_string();
    }
    if let Some(name) = m.strip_prefix("missing field ") {
        m = format!("expected a value for required field {name}, found none (missing field {name})");
    }
    m
}

/// Loads a model from its YAML file; the URDF path in the YAML is relative to
/// the YAML file's directory.
///
/// Errors: [`ModelError`], naming file, line, field, expected and found.
pub fn load(yaml_path: &Path) -> Result<Model, ModelError> {
    let yaml = read_file(yaml_path, Location { file: yaml_path.to_path_buf(), line: None }, "<file>", yaml_path.display().to_string())?;
    let spec = parse_spec(&yaml, yaml_path)?;
    let dir = yaml_path.parent().unwrap_or(Path::new(""));
    let urdf_path: PathBuf = dir.join(&spec.urdf);
    let ctx = Ctx { text: &yaml, file: yaml_path };
    let found = format!("{:?} (resolved to {})", spec.urdf.display().to_string(), urdf_path.display());
    let urdf = read_file(&urdf_path, ctx.at(&FieldPath::root().key("urdf")), "urdf", found)?;
    compile::compile(&spec, &ctx, &urdf, &urdf_path)
}

/// Loads a model from in-memory YAML and URDF texts (for tests and inline
/// models). The names are used in errors and in [`Model::source`]; the YAML's
/// `urdf:` entry is not used to find the URDF.
pub fn load_from_strs(yaml: &str, yaml_name: &Path, urdf: &str, urdf_name: &Path) -> Result<Model, ModelError> {
    let spec = parse_spec(yaml, yaml_name)?;
    let ctx = Ctx { text: yaml, file: yaml_name };
    compile::compile(&spec, &ctx, urdf, urdf_name)
}

/// Hex SHA-256 of the YAML bytes followed by the URDF bytes.
pub fn content_hash(yaml: &str, urdf: &str) -> String {
    let mut h = Sha256::new();
    h.update(yaml.as_bytes());
    h.update(urdf.as_bytes());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}
