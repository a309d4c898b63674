//! `sinew sweep`: run a parameter study (docs/studies.md) on every core, or
//! as a Slurm job array, into one study folder:
//!
//! - `study.json` — the manifest: the study file, its parameters and every run's index, hash and values;
//! - `runs/<hash>/result.json` — one run's status, error and metrics, written atomically;
//! - `runs.csv`, `runs.parquet` — the table, one row per run, sorted by run index;
//! - `timing.csv` — each run's wall time (the one non-reproducible output, kept out of the table);
//! - `slurm/` — the sbatch script and the tasks' logs (`--slurm`); `report/` — `sinew sweep report`.
//!
//! Study files, designs and the table are `sinew_study`'s; this module
//! executes the runs ([`execute`]), submits and collects Slurm arrays
//! ([`slurm`]) and draws the report ([`report`]).

mod cli;
pub mod execute;
pub mod report;
pub mod slurm;

use std::path::{Path, PathBuf};

use anyhow::Context;
use serde::{Deserialize, Serialize};
use sinew_study::{Study, Table};

pub use cli::{SweepAction, SweepArgs, sweep_command};
pub use execute::{SweepOptions, SweepOutcome, run_study};

/// The manifest file of a study folder.
pub const MANIFEST_FILE: &str = "study.json";

/// One run in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestRun {
    /// Run index.
    pub index: usize,
    /// Run hash.
    pub hash: String,
    /// Parameter values.
    pub values: Vec<f64>,
}

/// `study.json`: what a study folder holds runs of.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The study file, as given on the command line.
    pub study: String,
    /// The study's name.
    pub name: String,
    /// Parameter names (column names).
    pub parameters: Vec<String>,
    /// Every run.
    pub runs: Vec<ManifestRun>,
}

impl Manifest {
    /// Reads `DIR/study.json`.
    pub fn read(dir: &Path) -> anyhow::Result<Manifest> {
        let path = dir.join(MANIFEST_FILE);
        let text = std::fs::read_to_string(&path).with_context(|| format!("{}: not a study folder (no {MANIFEST_FILE})", dir.display()))?;
        serde_json::from_str(&text).with_context(|| format!("{}: not a study manifest", path.display()))
    }

    /// Writes `DIR/study.json` atomically.
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let text = serde_json::to_string_pretty(self)? + "\n";
        Ok(sinew_study::write_atomic(&dir.join(MANIFEST_FILE), text.as_bytes())?)
    }
}

/// `out/<study file stem>`.
pub fn default_out_dir(study: &Path) -> PathBuf {
    let stem = study.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "study".into());
    PathBuf::from("out").join(stem)
}

/// `runs/<hash>` of a study folder.
pub fn run_dir(dir: &Path, hash: &str) -> PathBuf {
    dir.join("runs").join(hash)
}

/// Reads a study folder's table (`runs.csv`).
pub fn read_table(dir: &Path) -> anyhow::Result<Table> {
    let manifest = Manifest::read(dir)?;
    let path = dir.join(sinew_study::CSV_FILE);
    let text = std::fs::read_to_string(&path).with_context(|| format!("{}: no table yet (run `sinew sweep` or `sinew sweep collect`)", path.display()))?;
    Ok(Table::from_csv(&text, manifest.parameters.len(), &path)?)
}

/// Loads the study and checks every run: the overrides applied to the base
/// YAML, then the model and scenario validation of `sinew run` on the result,
/// all before any run starts. Returns the study and the manifest.
pub fn prepare(study_path: &Path) -> anyhow::Result<(Study, Manifest, Vec<sinew_study::ResolvedRun>)> {
    let study = Study::load(study_path)?;
    let mut resolved = Vec::with_capacity(study.runs.len());
    for spec in &study.runs {
        let r = study.resolve(spec.index)?;
        execute::load_run(&study, &r)?;
        resolved.push(r);
    }
    let manifest = Manifest {
        study: study_path.display().to_string(),
        name: study.name.clone(),
        parameters: study.parameters.iter().map(|p| p.name.clone()).collect(),
        runs: resolved.iter().map(|r| ManifestRun { index: r.spec.index, hash: r.hash.clone(), values: r.spec.values.clone() }).collect(),
    };
    Ok((study, manifest, resolved))
}

/// `sinew sweep compare A B`: whether two study folders hold the same table
/// (`runs.csv` and `runs.parquet` byte for byte); the first difference if not.
pub fn compare(a: &Path, b: &Path) -> anyhow::Result<String> {
    let (ta, tb) = (read_table(a)?, read_table(b)?);
    if ta.parameters != tb.parameters || ta.metrics != tb.metrics {
        anyhow::bail!("the tables differ in their columns: {} has {} parameters and {} metrics, {} has {} and {}", a.display(), ta.parameters.len(), ta.metrics.len(), b.display(), tb.parameters.len(), tb.metrics.len());
    }
    if ta.rows.len() != tb.rows.len() {
        anyhow::bail!("the tables differ: {} has {} rows, {} has {}", a.display(), ta.rows.len(), b.display(), tb.rows.len());
    }
    for (ra, rb) in ta.rows.iter().zip(&tb.rows) {
        if ra != rb {
            anyhow::bail!("the tables differ at run {}: {:?} against {:?}", ra.index, ra, rb);
        }
    }
    for file in [sinew_study::CSV_FILE, sinew_study::PARQUET_FILE] {
        let (x, y) = (std::fs::read(a.join(file))?, std::fs::read(b.join(file))?);
        if x != y {
            anyhow::bail!("{file} differs byte for byte between {} and {}", a.display(), b.display());
        }
    }
    Ok(format!("identical: {} runs, {} parameters, {} metrics ({} and {} byte for byte)\n", ta.rows.len(), ta.parameters.len(), ta.metrics.len(), sinew_study::CSV_FILE, sinew_study::PARQUET_FILE))
}
