//! Every integration test of this package in one test binary: one link against the
//! heavy dependencies instead of one per file. Each module is one former test file;
//! `cargo test --release --test suite <module>::` runs one of them.

mod cli;
mod draw;
mod hostile;
mod live;
mod modes;
mod section;
mod sweep;
