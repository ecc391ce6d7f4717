//! Shared fixtures for the criterion benchmarks under `benches/benches/`.
//!
//! The benchmarks themselves live in `benches/benches/*.rs`; this library holds the model
//! generators they share, so that every benchmark builds its inputs the same way.
#![deny(missing_docs)]
