//! Python bindings for delkit: the native module `delkit._lib`.
//!
//! Not built yet: the bindings come in a later issue, on top of the Rust APIs. The crate is a
//! workspace member outside `default-members`, so `cargo test` at the root needs no Python.
#![deny(missing_docs)]
