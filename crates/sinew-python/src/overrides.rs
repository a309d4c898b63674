//! Loading a scenario and its model with values replaced by dotted paths
//! (`model.muscles.biceps.max_isometric_force`, `scenario.duration`).
//!
//! An override replaces (or adds) one entry of the YAML document before it is
//! parsed and checked, so an overridden value gets exactly the checks and
//! error messages of a value written in the file. A number is set by the
//! parameter paths of `sinew sweep` ([`sinew_study::overrides::ParamPath`]:
//! a list entered by the `name`, `link` or `joint` of an entry or by index,
//! an integer kept an integer); any other value (a string, a list, a
//! mapping such as a whole `integrator` block) by [`set_path`], which walks
//! the same paths. Without overrides for a file, the file's own text is
//! parsed (error lines are the file's lines); with them, the overridden
//! document is re-serialized and lines in errors refer to it.

use std::path::{Path, PathBuf};

use serde_yaml::Value;
use sinew_model::Model;
use sinew_scenario::Scenario;

/// An override that cannot be applied.
#[derive(Debug, thiserror::Error)]
pub enum OverrideError {
    /// The key does not start with `model.` or `scenario.`.
    #[error("override `{key}`: expected a key starting with `model.` or `scenario.`, found `{key}`")]
    Root {
        /// The override key.
        key: String,
    },
    /// A segment of the path names nothing in the document.
    #[error("override `{key}`: {file}: at `{at}`: expected {expected}, found {found}")]
    Path {
        /// The override key.
        key: String,
        /// The YAML file the path goes into.
        file: String,
        /// The path up to the failing segment.
        at: String,
        /// What the segment should name.
        expected: String,
        /// What is there.
        found: String,
    },
    /// A number's path, as `sinew sweep` words it.
    #[error("override `{key}`: {file}: expected {expected}")]
    Sweep {
        /// The override key.
        key: String,
        /// The YAML file the path goes into.
        file: String,
        /// What the path should be (and what was found).
        expected: String,
    },
    /// The file could not be read or parsed as YAML.
    #[error("{file}: {message}")]
    File {
        /// The file.
        file: String,
        /// Why.
        message: String,
    },
}

/// The fields an entry of a list is known by, in the order they are tried (as `sinew sweep`).
const NAME_FIELDS: [&str; 3] = sinew_study::overrides::ENTRY_KEYS;

/// Sets override `key` (`model.…` or `scenario.…`; `path` is the part after
/// the prefix) in `doc`: numbers through `sinew sweep`'s [`ParamPath`], other
/// values through [`set_path`].
///
/// [`ParamPath`]: sinew_study::overrides::ParamPath
fn set(doc: &mut Value, key: &str, path: &str, value: Value, file: &str) -> Result<(), OverrideError> {
    match value.as_f64() {
        Some(x) if value.is_number() => {
            let p = sinew_study::overrides::ParamPath::parse(key).map_err(|expected| OverrideError::Sweep { key: key.into(), file: file.into(), expected })?;
            p.set(doc, x).map_err(|expected| OverrideError::Sweep { key: key.into(), file: file.into(), expected })
        }
        _ => set_path(doc, path, value, key, file),
    }
}

/// Sets `path` (dotted segments) in `doc` to `value`; `key` and `file` are for errors.
pub fn set_path(doc: &mut Value, path: &str, value: Value, key: &str, file: &str) -> Result<(), OverrideError> {
    let segments: Vec<&str> = path.split('.').collect();
    let err = |i: usize, expected: String, found: String| OverrideError::Path {
        key: key.into(),
        file: file.into(),
        at: segments[..=i].join("."),
        expected,
        found,
    };
    if segments.iter().any(|s| s.is_empty()) {
        return Err(err(segments.len() - 1, "a dotted path of non-empty names".into(), format!("`{path}`")));
    }
    let mut node = doc;
    for (i, seg) in segments.iter().enumerate() {
        let last = i + 1 == segments.len();
        node = match node {
            Value::Mapping(m) => {
                let k = Value::String(seg.to_string());
                if last {
                    m.insert(k, value);
                    return Ok(());
                }
                m.entry(k).or_insert_with(|| Value::Mapping(Default::default()))
            }
            Value::Sequence(items) => {
                let names: Vec<String> = items.iter().filter_map(entry_name).collect();
                let found = match seg.parse::<usize>() {
                    Ok(k) if k < items.len() => Some(k),
                    Ok(_) => None,
                    Err(_) => items.iter().position(|e| entry_name(e).as_deref() == Some(seg)),
                };
                let Some(k) = found else {
                    return Err(err(
                        i,
                        format!("an index below {} or the name of an entry (one of: {})", items.len(), names.join(", ")),
                        format!("`{seg}`"),
                    ));
                };
                if last {
                    items[k] = value;
                    return Ok(());
                }
                &mut items[k]
            }
            other => {
                return Err(err(i.saturating_sub(1), format!("a mapping or a list to hold `{seg}`"), format!("the value {}", short(other))));
            }
        };
    }
    Ok(())
}

/// The name an entry of a list is known by, if any.
fn entry_name(entry: &Value) -> Option<String> {
    NAME_FIELDS.iter().find_map(|f| entry.get(*f).and_then(Value::as_str).map(str::to_string))
}

/// A YAML value in one line, for a message.
fn short(v: &Value) -> String {
    let s = serde_yaml::to_string(v).unwrap_or_default();
    let s = s.trim().replace('\n', " ");
    if s.chars().count() > 60 { format!("{}…", s.chars().take(60).collect::<String>()) } else { s }
}

/// The overrides split by document: (scenario paths, model paths), each path
/// without its `scenario.` / `model.` prefix.
pub type Split = (Vec<(String, String, Value)>, Vec<(String, String, Value)>);

/// Splits `overrides` (key → value) into scenario and model overrides.
pub fn split(overrides: &[(String, Value)]) -> Result<Split, OverrideError> {
    let mut out: Split = (Vec::new(), Vec::new());
    for (key, value) in overrides {
        if let Some(p) = key.strip_prefix("scenario.") {
            out.0.push((key.clone(), p.to_string(), value.clone()));
        } else if let Some(p) = key.strip_prefix("model.") {
            out.1.push((key.clone(), p.to_string(), value.clone()));
        } else {
            return Err(OverrideError::Root { key: key.clone() });
        }
    }
    Ok(out)
}

/// `text` (the YAML of `file`) with `paths` applied, re-serialized.
fn apply(text: &str, file: &Path, paths: &[(String, String, Value)]) -> Result<String, OverrideError> {
    let name = file.display().to_string();
    let mut doc: Value = serde_yaml::from_str(text).map_err(|e| OverrideError::File { file: name.clone(), message: e.to_string() })?;
    for (key, path, value) in paths {
        set(&mut doc, key, path, value.clone(), &name)?;
    }
    serde_yaml::to_string(&doc).map_err(|e| OverrideError::File { file: name, message: e.to_string() })
}

/// Reads a text file with the input limits of `sinew_input`.
fn read(path: &Path) -> anyhow::Result<String> {
    sinew_input::read_to_string(path).map_err(|e| match e {
        sinew_input::ReadError::Io(e) => anyhow::anyhow!("{}: expected a readable file, found: {e}", path.display()),
        sinew_input::ReadError::TooLarge(x) => anyhow::anyhow!("{}: expected {}, found {}", path.display(), x.expected, x.found),
    })
}

/// Loads the scenario at `path` and its model, as `sinew run` does
/// ([`sinew::run::load`]), with `overrides` applied to their YAML first.
pub fn load_with_overrides(path: &Path, overrides: &[(String, Value)]) -> anyhow::Result<(Scenario, Model)> {
    if overrides.is_empty() {
        return sinew::run::load(path);
    }
    let (scenario_paths, model_paths) = split(overrides)?;
    let scenario = if scenario_paths.is_empty() {
        sinew_scenario::load(path)?
    } else {
        let text = apply(&read(path)?, path, &scenario_paths)?;
        sinew_scenario::load_from_str(&text, path, path.parent().unwrap_or(Path::new("")))?
    };
    let model = if model_paths.is_empty() {
        sinew_model::load(&scenario.model_path).map_err(anyhow::Error::from)
    } else {
        load_model_overridden(&scenario.model_path, &model_paths)
    };
    // The context `sinew::run::load` gives a model error.
    let mut model = model.map_err(|e| {
        let line = scenario.locate("model").map(|l| format!(":{l}")).unwrap_or_default();
        e.context(format!("{}{line}: model: the model this scenario names could not be loaded", path.display()))
    })?;
    sinew::run::apply_scenario(path, &scenario, &mut model)?;
    Ok((scenario, model))
}

/// The model at `yaml_path` with `paths` applied; its URDF is found as
/// [`sinew_model::load`] finds it (relative to the YAML's directory).
fn load_model_overridden(yaml_path: &Path, paths: &[(String, String, Value)]) -> anyhow::Result<Model> {
    let text = apply(&read(yaml_path)?, yaml_path, paths)?;
    let doc: Value = serde_yaml::from_str(&text)?;
    let urdf_rel = doc.get("urdf").and_then(Value::as_str).map(PathBuf::from);
    let Some(urdf_rel) = urdf_rel else {
        // Let the model loader word the missing or mistyped field.
        sinew_model::parse_spec(&text, yaml_path)?;
        anyhow::bail!("{}: urdf: expected the path of a URDF file, found none", yaml_path.display());
    };
    let urdf_path = yaml_path.parent().unwrap_or(Path::new("")).join(urdf_rel);
    let urdf = read(&urdf_path)?;
    Ok(sinew_model::load_from_strs(&text, yaml_path, &urdf, &urdf_path)?)
}
