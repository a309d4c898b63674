//! Every integration test of `sinew-study` in one test binary; `cargo test
//! --release -p sinew-study --test suite <module>::` runs one module.

mod design;
mod overrides;
mod stats;
mod study;
mod table;

use std::path::{Path, PathBuf};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("workspace root")
}
