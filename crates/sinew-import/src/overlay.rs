//! The overlay: which imported bodies become flexible bones, with their
//! section properties (docs/model-format.md, "Importing OpenSim models").
//!
//! An overlay is a YAML file with one field, `flexible_links`, a list of
//! entries in exactly the model YAML's `flexible_links[]` schema (each
//! `link` naming a body of the `.osim` model). The importer checks the names
//! and copies the entries into the generated model YAML, where
//! `sinew_model::load` validates every field.

use std::path::{Path, PathBuf};

use serde_yaml::Value;
use sinew_osim::Document;

use crate::error::ImportError;

/// Largest overlay file read [bytes].
const MAX_BYTES: u64 = 16 << 20;

/// A parsed overlay.
#[derive(Debug, Clone)]
pub struct Overlay {
    /// The file, as named.
    pub file: PathBuf,
    /// Its text (kept with the imported model as `overlay.yaml`).
    pub text: String,
    links: Vec<Value>,
}

impl Overlay {
    /// Reads and parses an overlay file.
    pub fn read(path: &Path) -> Result<Overlay, ImportError> {
        let err = |expected: &str, found: String| ImportError::Overlay { file: path.to_path_buf(), line: None, field: "<file>".into(), expected: expected.into(), found };
        let len = std::fs::metadata(path).map_err(|e| err("a readable overlay file", e.to_string()))?.len();
        if len > MAX_BYTES {
            return Err(err("a file of at most 16 MiB", format!("{len} bytes")));
        }
        let text = std::fs::read_to_string(path).map_err(|e| err("a readable UTF-8 overlay file", e.to_string()))?;
        Overlay::parse(&text, path)
    }

    /// Parses overlay text; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Overlay, ImportError> {
        let err = |line: Option<u32>, field: &str, expected: &str, found: String| ImportError::Overlay { file: file.to_path_buf(), line, field: field.into(), expected: expected.into(), found };
        let v: Value = serde_yaml::from_str(text).map_err(|e| err(e.location().map(|l| l.line() as u32), "<file>", "YAML", e.to_string()))?;
        let Value::Mapping(top) = v else {
            return Err(err(Some(1), "<root>", "a mapping with the field `flexible_links`", kind(&v)));
        };
        let mut links = Vec::new();
        for (k, val) in top {
            let key = k.as_str().unwrap_or("");
            if key != "flexible_links" {
                return Err(err(line_of(text, key), key, "only the field `flexible_links`", format!("field `{key}`")));
            }
            let Value::Sequence(items) = val else {
                return Err(err(line_of(text, key), key, "a list of flexible links", kind(&val)));
            };
            for (i, item) in items.into_iter().enumerate() {
                if item.get("link").and_then(Value::as_str).is_none() {
                    return Err(err(line_of(text, "flexible_links"), &format!("flexible_links[{i}].link"), "the name of a body of the model", "none".into()));
                }
                links.push(item);
            }
        }
        Ok(Overlay { file: file.to_path_buf(), text: text.to_string(), links })
    }

    /// The bodies the overlay makes flexible.
    pub fn links(&self) -> Vec<&str> {
        self.links.iter().filter_map(|l| l.get("link").and_then(Value::as_str)).collect()
    }

    /// `(link, unit axis, length)` of every flexible link that gives a
    /// numeric `length` (the loader checks the rest).
    pub fn beams(&self) -> Vec<(String, [f64; 3], f64)> {
        self.links
            .iter()
            .filter_map(|l| {
                let name = l.get("link")?.as_str()?.to_string();
                let length = l.get("length")?.as_f64()?;
                let axis: Vec<f64> = match l.get("axis") {
                    Some(Value::Sequence(a)) => a.iter().filter_map(Value::as_f64).collect(),
                    _ => vec![1.0, 0.0, 0.0],
                };
                let n = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
                (axis.len() == 3 && n > 0.0).then(|| (name, [axis[0] / n, axis[1] / n, axis[2] / n], length))
            })
            .collect()
    }

    /// Checks that every link is a body of `doc`, and gives the model YAML's
    /// `flexible_links` section.
    pub(crate) fn check(&self, doc: &Document) -> Result<String, ImportError> {
        for (i, name) in self.links().into_iter().enumerate() {
            if doc.model.find_body(name).is_none() {
                let bodies: Vec<&str> = doc.model.bodies.iter().map(|b| b.name.as_str()).collect();
                return Err(ImportError::Overlay {
                    file: self.file.clone(),
                    line: line_of(&self.text, &format!("link: {name}")).or_else(|| line_of(&self.text, "link")),
                    field: format!("flexible_links[{i}].link"),
                    expected: format!("a body of {} ({})", doc.file.display(), bodies.join(", ")),
                    found: format!("`{name}`"),
                });
            }
        }
        if self.links.is_empty() {
            return Ok(String::new());
        }
        let body = serde_yaml::to_string(&Value::Sequence(self.links.clone())).unwrap_or_default();
        let indented: String = body.lines().map(|l| format!("  {l}\n")).collect();
        Ok(format!("\n# Flexible bones from the overlay (kept beside this file as overlay.yaml; its comments give the sources).\nflexible_links:\n{indented}"))
    }
}

fn kind(v: &Value) -> String {
    match v {
        Value::Null => "nothing".into(),
        Value::Bool(_) => "a boolean".into(),
        Value::Number(_) => "a number".into(),
        Value::String(_) => "a string".into(),
        Value::Sequence(_) => "a list".into(),
        Value::Mapping(_) => "a mapping".into(),
        Value::Tagged(_) => "a tagged value".into(),
    }
}

/// 1-based line of the first line containing `needle` followed by nothing but a value.
fn line_of(text: &str, needle: &str) -> Option<u32> {
    text.lines().position(|l| l.trim_start().trim_start_matches("- ").starts_with(needle)).map(|i| i as u32 + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_field_is_named_with_its_line() {
        let e = Overlay::parse("flexible_links: []\ncolour: red\n", Path::new("o.yaml")).unwrap_err().to_string();
        assert_eq!(e, "o.yaml:2: colour: expected only the field `flexible_links`, found field `colour`");
    }

    #[test]
    fn link_without_name_is_refused() {
        let e = Overlay::parse("flexible_links:\n  - { length: 0.3 }\n", Path::new("o.yaml")).unwrap_err().to_string();
        assert!(e.contains("flexible_links[0].link: expected the name of a body"), "{e}");
    }
}
