//! [`Report`]: what became of every element of the `.osim` file.

/// What the importer did with one element.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Expressed exactly in the sinew model (with an optional note, e.g. an
    /// OpenSim default written out).
    Translated(Option<String>),
    /// Expressed, but not exactly as OpenSim computes it: how it differs.
    Approximated(String),
    /// Not in the sinew model (needs `allow_partial`): why.
    LeftOut(String),
    /// Not part of a simulation model (visual geometry, markers, groups,
    /// `<defaults>`): listed, never needed.
    NotModelled(String),
}

/// One element and its outcome.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// OpenSim class or property name, e.g. `CustomJoint`, `Thelen2003Muscle`, `default_speed_value`.
    pub kind: String,
    /// The element's name (empty when it has none).
    pub name: String,
    /// 1-based line in the `.osim` file.
    pub line: u32,
    /// Element path from the document root.
    pub path: String,
    /// What became of it.
    pub outcome: Outcome,
}

/// Every element of the model and its outcome, in translation order.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Report {
    /// The entries.
    pub entries: Vec<Entry>,
}

impl Report {
    /// Adds an entry.
    pub(crate) fn push(&mut self, kind: &str, name: &str, line: u32, path: &str, outcome: Outcome) {
        self.entries.push(Entry { kind: kind.to_string(), name: name.to_string(), line, path: path.to_string(), outcome });
    }
    /// The entries left out.
    pub fn left_out(&self) -> impl Iterator<Item = (&Entry, &str)> {
        self.entries.iter().filter_map(|e| match &e.outcome {
            Outcome::LeftOut(why) => Some((e, why.as_str())),
            _ => None,
        })
    }
    /// The entries approximated.
    pub fn approximated(&self) -> impl Iterator<Item = (&Entry, &str)> {
        self.entries.iter().filter_map(|e| match &e.outcome {
            Outcome::Approximated(how) => Some((e, how.as_str())),
            _ => None,
        })
    }
    /// The entries translated exactly.
    pub fn translated(&self) -> impl Iterator<Item = &Entry> {
        self.entries.iter().filter(|e| matches!(e.outcome, Outcome::Translated(_)))
    }
    /// The entries not part of a simulation model.
    pub fn not_modelled(&self) -> impl Iterator<Item = &Entry> {
        self.entries.iter().filter(|e| matches!(e.outcome, Outcome::NotModelled(_)))
    }
}
