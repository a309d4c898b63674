//! Parameter paths into the model and scenario YAML, and setting them.
//!
//! A path is `model.` or `scenario.` followed by keys separated by dots. A
//! list is entered by the `name`, `link` or `joint` of one of its entries
//! (`model.muscles.biceps.max_isometric_force`,
//! `model.flexible_links.forearm.youngs_modulus`) or by a 0-based index.

use serde_yaml::Value;

/// Which document a path points into.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Document {
    /// The model YAML.
    Model,
    /// The scenario YAML.
    Scenario,
}

/// A parsed parameter path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParamPath {
    /// The document.
    pub document: Document,
    /// Keys below the document's root.
    pub keys: Vec<String>,
}

/// Keys that name an entry of a list, tried in this order.
pub const ENTRY_KEYS: [&str; 3] = ["name", "link", "joint"];

impl ParamPath {
    /// Parses `model.a.b` / `scenario.a.b`; the error says what was expected.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut parts = text.split('.');
        let document = match parts.next() {
            Some("model") => Document::Model,
            Some("scenario") => Document::Scenario,
            _ => return Err("a path starting with `model.` or `scenario.`".into()),
        };
        let keys: Vec<String> = parts.map(str::to_string).collect();
        if keys.is_empty() || keys.iter().any(String::is_empty) {
            return Err("a path of dot-separated, non-empty keys after `model.` or `scenario.`".into());
        }
        Ok(ParamPath { document, keys })
    }

    /// The number at this path in `root`, if there is one (`Ok(None)`: the
    /// last key is absent from an existing mapping).
    pub fn get(&self, root: &Value) -> Result<Option<f64>, String> {
        let (parent, last) = self.walk(root)?;
        match lookup(parent, last) {
            Some((_, v)) => number(v).map(Some).ok_or_else(|| format!("a number at `{}`, found {}", self.display_upto(self.keys.len()), kind(v))),
            None if parent.is_mapping() => Ok(None),
            None => Err(missing(parent, last, &self.display_upto(self.keys.len() - 1))),
        }
    }

    /// Sets the number at this path in `root` to `value`: an integer when the
    /// value there is an integer (then `value` must be integral), a float
    /// otherwise. A key absent from an existing mapping is added (the model
    /// and scenario validation then checks that the field exists).
    pub fn set(&self, root: &mut Value, value: f64) -> Result<(), String> {
        // Check first (immutably), with the messages of `get`.
        let old = self.get(root)?;
        let mut node = root;
        for key in &self.keys[..self.keys.len() - 1] {
            node = match child_mut(node, key) {
                Some(v) => v,
                None => return Err(format!("`{key}` to exist")),
            };
        }
        let last = self.keys.last().expect("parsed paths have a key");
        let integer = match &old {
            Some(_) => lookup(node, last).is_some_and(|(_, v)| v.is_i64() || v.is_u64()),
            None => false,
        };
        let new = if integer {
            if value.fract() != 0.0 || value.abs() > 9.0e15 {
                return Err(format!("an integer at `{}` (the model or scenario has one there), found {value}", self.display_upto(self.keys.len())));
            }
            Value::Number((value as i64).into())
        } else {
            Value::Number(value.into())
        };
        match node {
            Value::Mapping(m) => {
                m.insert(Value::String(last.clone()), new);
            }
            Value::Sequence(s) => {
                let i = entry_index(s, last).expect("checked by get");
                s[i] = new;
            }
            _ => unreachable!("checked by get"),
        }
        Ok(())
    }

    /// `model.a.b` up to `n` keys.
    fn display_upto(&self, n: usize) -> String {
        let head = match self.document {
            Document::Model => "model",
            Document::Scenario => "scenario",
        };
        std::iter::once(head).chain(self.keys[..n].iter().map(String::as_str)).collect::<Vec<_>>().join(".")
    }

    /// The container holding the last key, and that key.
    fn walk<'v>(&self, root: &'v Value) -> Result<(&'v Value, &str), String> {
        let mut node = root;
        for (depth, key) in self.keys[..self.keys.len() - 1].iter().enumerate() {
            node = match lookup(node, key) {
                Some((_, v)) => v,
                None => return Err(missing(node, key, &self.display_upto(depth))),
            };
        }
        Ok((node, self.keys.last().expect("parsed paths have a key")))
    }
}

/// The entry `key` of a mapping, or of a list by entry key or index.
fn lookup<'v>(node: &'v Value, key: &str) -> Option<(usize, &'v Value)> {
    match node {
        Value::Mapping(m) => m.get(key).map(|v| (0, v)),
        Value::Sequence(s) => entry_index(s, key).map(|i| (i, &s[i])),
        _ => None,
    }
}

/// The mutable child `key` of a mapping or list.
fn child_mut<'v>(node: &'v mut Value, key: &str) -> Option<&'v mut Value> {
    match node {
        Value::Mapping(m) => m.get_mut(key),
        Value::Sequence(s) => entry_index(s, key).map(move |i| &mut s[i]),
        _ => None,
    }
}

/// The list entry whose `name`/`link`/`joint` is `key`, else index `key`.
fn entry_index(s: &[Value], key: &str) -> Option<usize> {
    for field in ENTRY_KEYS {
        if let Some(i) = s.iter().position(|e| e.get(field).and_then(Value::as_str) == Some(key)) {
            return Some(i);
        }
    }
    key.parse::<usize>().ok().filter(|&i| i < s.len())
}

/// The names a container offers, for the error.
fn offered(node: &Value) -> String {
    match node {
        Value::Mapping(m) => m.keys().filter_map(Value::as_str).collect::<Vec<_>>().join(", "),
        Value::Sequence(s) => {
            let names: Vec<String> = s
                .iter()
                .enumerate()
                .map(|(i, e)| ENTRY_KEYS.iter().find_map(|k| e.get(*k).and_then(Value::as_str)).map(str::to_string).unwrap_or(i.to_string()))
                .collect();
            names.join(", ")
        }
        _ => String::new(),
    }
}

/// "a key of `here` (one of: …), found `key`" — or why `here` has no keys.
fn missing(node: &Value, key: &str, here: &str) -> String {
    match node {
        Value::Mapping(_) | Value::Sequence(_) => format!("a key of `{here}` (one of: {}), found `{key}`", offered(node)),
        _ => format!("a mapping or list at `{here}`, found {}", kind(node)),
    }
}

/// A YAML number as f64.
fn number(v: &Value) -> Option<f64> {
    v.as_f64()
}

/// What a YAML value is, for messages.
pub fn kind(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the string `{s}`"),
        Value::Sequence(_) => "a list".into(),
        Value::Mapping(_) => "a mapping".into(),
        Value::Tagged(t) => format!("a value tagged {}", t.tag),
    }
}
