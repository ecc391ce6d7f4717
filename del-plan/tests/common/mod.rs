//! Helpers the command-line tests share: where the files are, and how to run `delkit`.

#![allow(dead_code)] // Each test file uses the helpers it needs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A file of the shared EPDDL corpus.
pub fn corpus(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/epddl")
        .join(file)
}

/// A file of the pass-through example's EPDDL.
pub fn pass_through(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/pass-through/epddl")
        .join(file)
}

/// Runs `delkit` with `args`.
pub fn delkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_delkit"))
        .args(args)
        .output()
        .expect("delkit runs")
}
