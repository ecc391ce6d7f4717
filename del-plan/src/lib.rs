//! EPDDL front end and epistemic planners over `del-core` models.
//!
//! This crate will hold the EPDDL lexer, parser, type checker and grounder, the built-in
//! action-type libraries, the ground JSON format, and the search strategies (breadth-first,
//! A*, AO*) with their validator. Nothing is implemented yet; see the issues.
#![deny(missing_docs)]
