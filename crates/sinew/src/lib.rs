//! The sinew runner: scenario execution, model checking and modal analysis
//! behind the `sinew` command. The library form lets the workspace tests drive
//! exactly what the command does.

#![warn(missing_docs)]

pub mod bench;
pub mod check;
pub mod draw;
pub mod energy;
pub mod events;
pub mod figures;
pub mod files;
pub mod live;
pub mod modes;
pub mod output;
pub mod plots;
pub mod run;
pub mod sample;
