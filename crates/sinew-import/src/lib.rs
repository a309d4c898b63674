//! # sinew-import
//!
//! Translates an OpenSim model (an `.osim` file read by `sinew-osim`) into a
//! sinew model: the URDF (links with OpenSim's mass, mass centre and inertia,
//! fixed joints at the joints' parent frames), the model YAML (custom joints
//! with OpenSim's SpatialTransforms and coordinates, coupled coordinates,
//! gravity, the muscles in their OpenSim classes with every property, their
//! paths with conditional and moving points and wrap surfaces) and a README,
//! with a [`Report`] of what became of every element: translated, approximated
//! (how) or left out (why). Nothing is dropped silently: an element with no
//! translation is an [`ImportError::Untranslatable`] naming file, line and
//! element path, unless [`Options::allow_partial`] leaves it out and lists it
//! (in the README and in the YAML's `import.left_out`).
//!
//! ```no_run
//! use std::path::Path;
//! let options = sinew_import::Options::new("arm26", "arm26.osim");
//! let out = sinew_import::import_file(Path::new("arm26.osim"), &options)?;
//! std::fs::write("arm26.urdf", &out.urdf)?;
//! std::fs::write("arm26.yaml", &out.yaml)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! An [`Overlay`] names the bodies that become flexible bones (the
//! `flexible_links` of the model YAML); the importer copies it into the
//! generated YAML, so re-importing with the same overlay gives the same files.
#![warn(missing_docs)]

mod bodies;
pub mod error;
mod forces;
mod frames;
mod joints;
mod muscles;
pub mod overlay;
mod readme;
pub mod report;
mod text;

use std::path::Path;

use sinew_osim::{Document, Model};

pub use error::{ImportError, Refusal};
pub use overlay::Overlay;
pub use report::{Entry, Outcome, Report};

/// How to import.
#[derive(Debug, Clone)]
pub struct Options {
    /// Leave out what has no translation (listed in the report, the README
    /// and the YAML's `import.left_out`) instead of refusing the model.
    pub allow_partial: bool,
    /// Bodies that become flexible bones.
    pub overlay: Option<Overlay>,
    /// File stem of the outputs: `<stem>.urdf`, `<stem>.yaml`.
    pub stem: String,
    /// The `.osim` file's name as it is kept beside the outputs (for the README and `import.source`).
    pub source_name: String,
    /// A picture of the model beside the outputs (e.g. `arm26.png` from `sinew draw`), shown in the README.
    pub picture: Option<String>,
}

impl Options {
    /// Strict import (nothing left out), no overlay.
    pub fn new(stem: &str, source_name: &str) -> Self {
        Options { allow_partial: false, overlay: None, stem: stem.to_string(), source_name: source_name.to_string(), picture: None }
    }
}

/// The translated model.
#[derive(Debug, Clone)]
pub struct Import {
    /// `<stem>.urdf`.
    pub urdf: String,
    /// `<stem>.yaml`.
    pub yaml: String,
    /// `README.md`.
    pub readme: String,
    /// What became of every element.
    pub report: Report,
}

/// Reads `path` with `sinew_osim::read` and imports it.
pub fn import_file(path: &Path, options: &Options) -> Result<Import, ImportError> {
    let doc = sinew_osim::read(path)?;
    import(&doc, options)
}

/// Imports a read `.osim` document.
pub fn import(doc: &Document, options: &Options) -> Result<Import, ImportError> {
    let beams = options.overlay.as_ref().map_or_else(Vec::new, |o| {
        o.beams().into_iter().filter_map(|(name, axis, length)| Some(Beam { body: doc.model.find_body(&name)?, axis, length })).collect()
    });
    let mut tx = Tx { doc, m: &doc.model, report: Report::default(), refusals: Vec::new(), allow_partial: options.allow_partial, beams, ends: Vec::new() };
    let tree = bodies::tree(&tx)?;
    let joints = joints::translate(&mut tx, &tree)?;
    let couplers = joints::couplers(&mut tx)?;
    let contact = forces::contact_geometry(&mut tx)?;
    let wraps = muscles::wrap_surfaces(&mut tx);
    let muscles = muscles::translate(&mut tx)?;
    forces::other_forces(&mut tx);
    forces::unread(&mut tx);
    let flexible = match &options.overlay {
        Some(o) => o.check(doc)?,
        None => String::new(),
    };
    if !tx.refusals.is_empty() {
        return Err(ImportError::Untranslatable { file: doc.file.clone(), items: tx.refusals });
    }
    let links = bodies::links(&mut tx, &contact);
    let ends = bodies::beam_ends(&mut tx);
    let urdf = bodies::urdf(&tx, options, &(links + &ends), &joints.urdf);
    let mut yaml = header(&tx, options);
    yaml += &joints.yaml;
    yaml += &couplers;
    yaml += &wraps;
    yaml += &flexible;
    yaml += &muscles;
    yaml += &import_section(&tx.report, options);
    let readme = readme::readme(&tx, options);
    Ok(Import { urdf, yaml, readme, report: tx.report })
}

/// Translation state: the document, the report, the refusals.
pub(crate) struct Tx<'a> {
    pub doc: &'a Document,
    pub m: &'a Model,
    pub report: Report,
    pub refusals: Vec<Refusal>,
    pub allow_partial: bool,
    /// The overlay's flexible bodies.
    pub beams: Vec<Beam>,
    /// Rigid ends added to flexible bodies: `(body, distal)` (distal: past the beam's length; else before its origin).
    pub ends: Vec<(usize, bool)>,
}

/// A body the overlay makes flexible: a beam from its frame origin along `axis`.
pub(crate) struct Beam {
    pub body: usize,
    pub axis: [f64; 3],
    pub length: f64,
}

/// How far outside `[0, length]` a station may be and still sit on the beam [m]
/// (round-off of the positions written).
const STATION_SLACK: f64 = 1e-12;

impl Tx<'_> {
    /// The link for a MovingPathPoint of `body`: on a flexible body the rigid
    /// end link at the clamp (a moving point has no fixed station on the beam;
    /// the clamp section neither deflects nor turns, so the point moves as
    /// OpenSim's does relative to the body's rigid frame, and not with the bending).
    pub fn attach_moving(&mut self, body: Option<usize>, point: &str, line: u32, path: &str) -> String {
        let name = self.link(body).to_string();
        let Some(b) = body.filter(|b| self.beams.iter().any(|x| x.body == *b)) else { return name };
        if !self.ends.contains(&(b, false)) {
            self.ends.push((b, false));
        }
        self.approx("MovingPathPoint", point, line, path, format!("on the flexible `{name}`: carried by its rigid end link at the clamp, so it does not follow the bone's bending"));
        end_name(&name, false)
    }

    /// The link and position for something fixed in `body` at `p` (body
    /// frame): on a flexible body, a station outside the beam's `[0, L]`
    /// goes to a rigid end link (`<body>_proximal` at the beam's clamp,
    /// `<body>_distal` at its tip), since sinew places everything on a
    /// flexible link at a station of the beam.
    pub fn attach(&mut self, body: Option<usize>, p: [f64; 3]) -> (String, [f64; 3]) {
        let name = self.link(body).to_string();
        let Some(b) = body else { return (name, p) };
        let Some(beam) = self.beams.iter().find(|x| x.body == b) else { return (name, p) };
        let a = beam.axis;
        let station = p[0] * a[0] + p[1] * a[1] + p[2] * a[2];
        let (distal, shift) = if station < -STATION_SLACK {
            (false, 0.0)
        } else if station > beam.length + STATION_SLACK {
            (true, beam.length)
        } else {
            return (name, p);
        };
        if !self.ends.contains(&(b, distal)) {
            self.ends.push((b, distal));
        }
        (end_name(&name, distal), [p[0] - shift * a[0], p[1] - shift * a[1], p[2] - shift * a[2]])
    }
    /// Element path of an object of a Set.
    pub fn elem(&self, set: &str, kind: &str, name: &str) -> String {
        format!("/OpenSimDocument/Model[@name={}]/{set}/objects/{kind}[@name={name}]", self.m.name)
    }
    /// Records an exact translation.
    pub fn ok(&mut self, kind: &str, name: &str, line: u32, path: &str, note: Option<String>) {
        self.report.push(kind, name, line, path, Outcome::Translated(note));
    }
    /// Records an approximation.
    pub fn approx(&mut self, kind: &str, name: &str, line: u32, path: &str, how: impl Into<String>) {
        self.report.push(kind, name, line, path, Outcome::Approximated(how.into()));
    }
    /// Records an element left out; a refusal unless `allow_partial`.
    pub fn left_out(&mut self, kind: &str, name: &str, line: u32, path: &str, why: impl Into<String>) {
        let why = why.into();
        if !self.allow_partial {
            self.refusals.push(Refusal { line, path: path.to_string(), reason: why.clone() });
        }
        self.report.push(kind, name, line, path, Outcome::LeftOut(why));
    }
    /// An element whose structure sinew cannot express.
    pub fn hard(&self, line: u32, path: &str, expected: impl Into<String>, found: impl Into<String>) -> ImportError {
        ImportError::Element { file: self.doc.file.clone(), line, path: path.to_string(), expected: expected.into(), found: found.into() }
    }
    /// The URDF link name of a body (`None` = ground).
    pub fn link(&self, body: Option<usize>) -> &str {
        body.map_or(self.m.ground_name.as_str(), |b| self.m.bodies[b].name.as_str())
    }
}

/// The rigid end link of a flexible body.
pub(crate) fn end_name(body: &str, distal: bool) -> String {
    format!("{body}_{}", if distal { "distal" } else { "proximal" })
}

/// The YAML's first lines: provenance, credits, name, URDF, gravity.
fn header(tx: &Tx<'_>, options: &Options) -> String {
    let m = tx.m;
    let mut s = format!(
        "# {}: imported from {} (OpenSim model file format {}) by `sinew import`.\n\
         # Generated: re-import rather than edit (an overlay.yaml beside it is kept).\n\
         # What was translated, approximated and left out: README.md and `import:` below.\n",
        m.name, options.source_name, tx.doc.version
    );
    if let Some(c) = &m.credits {
        s += "#\n# Credits (from the .osim file):\n";
        s += &text::comment(c);
    }
    if let Some(p) = &m.publications {
        s += "# Publications (from the .osim file):\n";
        s += &text::comment(p);
    }
    let g = m.gravity.map_or([0.0, -9.80665, 0.0], |g| [g.x, g.y, g.z]);
    s += &format!("name: {}\nurdf: {}.urdf\n", text::name(&m.name), options.stem);
    s += &format!("gravity: {}    # m/s^2, OpenSim's ground frame (the URDF root link)\n", text::vec3(&g));
    s += "joint_limits: { enforce: false }    # OpenSim joints have no stops; the custom joints have no URDF <limit>s\n";
    s
}

/// `import:`: the source file and the machine-readable lists.
fn import_section(report: &Report, options: &Options) -> String {
    let mut s = format!("import:\n  source: {}\n", text::name(&options.source_name));
    let item = |e: &Entry, why: &str| {
        format!("    - {{ element: {}, name: {}, line: {}, reason: {} }}\n", text::name(&e.kind), text::quote(&e.name), e.line, text::quote(why))
    };
    let left: Vec<String> = report.left_out().map(|(e, w)| item(e, w)).collect();
    let approx: Vec<String> = report.approximated().map(|(e, w)| item(e, w)).collect();
    s += if left.is_empty() { "  left_out: []\n" } else { "  left_out:\n" };
    s += &left.concat();
    s += if approx.is_empty() { "  approximated: []\n" } else { "  approximated:\n" };
    s += &approx.concat();
    s
}
