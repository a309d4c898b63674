//! Every integration test of this package in one test binary: one link against the
//! heavy dependencies instead of one per file. Each module is one former test file;
//! `cargo test --release --test suite <module>::` runs one of them.

mod detection;
mod energy;
mod friction;
mod limits;
mod normal_law;
mod pairs;
mod potential;
mod restitution;
mod spec;
