//! The imported model's README: provenance, credits, and what became of
//! every element (translated, approximated and how, left out and why).

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::muscles::WRAP_NOTE;
use crate::report::{Entry, Outcome};
use crate::{Options, Tx};

/// The README text.
pub(crate) fn readme(tx: &Tx<'_>, options: &Options) -> String {
    let m = tx.m;
    let r = &tx.report;
    let mut s = String::new();
    let _ = writeln!(s, "# {} (imported from OpenSim)\n", m.name);
    let _ = writeln!(
        s,
        "`{stem}.urdf` and `{stem}.yaml` are OpenSim's `{src}` translated by `sinew import {src} --out <this directory>{partial}{ov}` \
         (re-import rather than edit; `overlay.yaml`, when present, is used again).\n",
        stem = options.stem,
        src = options.source_name,
        partial = if tx.allow_partial { " --allow-partial" } else { "" },
        ov = if options.overlay.is_some() { " --overlay overlay.yaml" } else { "" },
    );
    if let Some(pic) = &options.picture {
        let _ = writeln!(
            s,
            "![{} drawn by sinew draw]({pic})\n\n*`sinew draw {}.yaml`: rigid bones grey, flexible bones blue, muscle paths red. \
             The world frame is OpenSim's ground, whose y axis is up, so sinew draw's views (along −x and +y) show the model lying along y.*\n",
            m.name, options.stem
        );
    }
    if let Some(c) = &m.credits {
        let _ = writeln!(s, "## Credits (from the .osim file)\n\n{}\n", c.trim());
    }
    if let Some(p) = &m.publications {
        let _ = writeln!(s, "## Publications (from the .osim file)\n\n{}\n", p.trim());
    }
    let _ = writeln!(s, "## What was translated\n");
    let _ = writeln!(s, "| element | translated | approximated | left out |\n|---|---|---|---|");
    let mut counts: BTreeMap<&str, [usize; 3]> = BTreeMap::new();
    for e in &r.entries {
        let slot = match e.outcome {
            Outcome::Translated(_) => 0,
            Outcome::Approximated(_) => 1,
            Outcome::LeftOut(_) => 2,
            Outcome::NotModelled(_) => continue,
        };
        counts.entry(e.kind.as_str()).or_default()[slot] += 1;
    }
    for (k, c) in &counts {
        let _ = writeln!(s, "| {k} | {} | {} | {} |", c[0], c[1], c[2]);
    }
    let notes: Vec<&Entry> = r.translated().filter(|e| matches!(&e.outcome, Outcome::Translated(Some(_)))).collect();
    if !notes.is_empty() {
        let _ = writeln!(s, "\nNotes on exact translations:\n");
        for e in notes {
            if let Outcome::Translated(Some(n)) = &e.outcome {
                let _ = writeln!(s, "- {} `{}` (line {}): {n}", e.kind, e.name, e.line);
            }
        }
    }
    let approx: Vec<(&Entry, &str)> = r.approximated().filter(|(_, how)| *how != WRAP_NOTE).collect();
    let wraps = r.approximated().filter(|(_, how)| *how == WRAP_NOTE).count();
    let _ = writeln!(s, "\n## Approximated\n");
    if approx.is_empty() && wraps == 0 {
        let _ = writeln!(s, "Nothing.");
    }
    s += &grouped(&approx);
    if wraps > 0 {
        let _ = writeln!(
            s,
            "- {wraps} wrap object(s): {WRAP_NOTE}. Path lengths agree with OpenSim's where no wrap object is active; \
             where one is, sinew's path is the shortest one over the surface, continuous in the coordinates, \
             and OpenSim's differs where its own wrapping switches on or off discontinuously or its moment arm \
             departs from -dL/dq (tests/fixtures/opensim/README.md)."
        );
    }
    let _ = writeln!(s, "\n## Left out\n");
    let left: Vec<(&Entry, &str)> = r.left_out().collect();
    if left.is_empty() {
        let _ = writeln!(s, "Nothing.");
    }
    s += &grouped(&left);
    let mut display: BTreeMap<&str, usize> = BTreeMap::new();
    for e in r.not_modelled() {
        *display.entry(e.kind.as_str()).or_default() += 1;
    }
    if !display.is_empty() {
        let list: Vec<String> = display.iter().map(|(k, n)| format!("{n} {k}")).collect();
        let _ = writeln!(s, "\nNot part of a simulation model (display data, markers, groups): {}.", list.join(", "));
    }
    s += &crate::forces::contact_notes(tx);
    if let Some(o) = &options.overlay {
        let _ = writeln!(s, "\n## Flexible bones\n\nFrom `overlay.yaml`: {} (section properties and their sources are in that file).", o.links().join(", "));
    }
    s
}

/// One bullet per (kind, reason), naming every element it applies to with its line.
fn grouped(items: &[(&Entry, &str)]) -> String {
    let mut groups: Vec<((&str, &str), Vec<String>)> = Vec::new();
    for (e, why) in items {
        let key = (e.kind.as_str(), *why);
        let label = if e.name.is_empty() { format!("line {}", e.line) } else { format!("`{}` (line {})", e.name, e.line) };
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(label),
            None => groups.push((key, vec![label])),
        }
    }
    let mut s = String::new();
    for ((kind, why), names) in groups {
        let _ = writeln!(s, "- {kind} {}: {why}", names.join(", "));
    }
    s
}
