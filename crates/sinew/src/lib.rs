//! The sinew runner: scenario execution, model checking, drawing, benchmarking
//! and modal analysis behind the `sinew` command (`run`, `check`, `draw`,
//! `bench`, `modes`, `section`, `sweep`, `import`), and the file and figure writing that the live recorder
//! `sinew-record` shares (`src/bin/` holds it and `sinew-strain-monitor`). The
//! library form lets the workspace tests drive exactly what the command does.

#![warn(missing_docs)]

pub mod bench;
pub mod budget;
pub mod check;
pub mod columnar;
pub mod draw;
pub mod energy;
pub mod events;
pub mod figures;
pub mod guard;
pub mod import;
pub mod files;
pub mod live;
pub mod modes;
pub mod output;
pub mod plots;
pub mod run;
pub mod sample;
pub mod stress;
pub mod section;
pub mod sweep;
