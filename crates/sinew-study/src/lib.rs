//! Parameter studies of sinew: how a run's results change with its inputs.
//!
//! A study file (`docs/studies.md`) names a base scenario and the model or
//! scenario fields to vary, each with a design: listed values, a grid, or
//! seeded random / Latin-hypercube samples of a uniform, normal or log-normal
//! distribution, as absolute values or as factors of the base value;
//! combined full-factorially or jointly. [`Study::load`] reads it, checks
//! every path against the base files and expands the runs;
//! [`Study::resolve`] gives a run's model and scenario YAML with the
//! overrides applied and the run's hash. After the runs (the `sinew sweep`
//! command executes them), [`Table::from_results`] builds the table of
//! parameters and metrics, written as `runs.csv` and `runs.parquet`, and
//! [`stats::spearman_bootstrap`] ranks the parameters' influence.
//!
//! This crate knows nothing of the runner: it reads `summary.json` as JSON
//! ([`metrics_from_summary`]).

#![warn(missing_docs)]

pub mod design;
mod error;
mod metrics;
pub mod overrides;
pub mod stats;
mod study;
mod table;

pub use error::StudyError;
pub use metrics::metrics_from_summary;
pub use study::{Combination, Grid, MAX_RUNS, Mode, Parameter, ResolvedRun, RunSpec, Source, Study, run_hash};
pub use table::{COMPLETED, CSV_FILE, FAILED, ID_COLUMNS, PARQUET_FILE, Row, RunResult, TIMING_FILE, Table, number, timing_csv, write_atomic};
