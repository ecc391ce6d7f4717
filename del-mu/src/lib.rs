//! A μ-calculus evaluator over grid cells × the worlds of a `del-core` model.
//!
//! This crate will hold the formula language (grid modalities, fixed points, epistemic
//! modalities), a reference Kleene evaluator and a fast semi-naive evaluator that agree
//! exactly. Nothing is implemented yet; see the issues.
#![deny(missing_docs)]
