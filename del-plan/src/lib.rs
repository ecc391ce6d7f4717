//! EPDDL front end and epistemic planners over `del-core` models.
//!
//! [`epddl`] holds the EPDDL lexer, error-tolerant parser, AST, diagnostics and type checker;
//! [`library`] the built-in action-type libraries `basic` and `intermediate`. The grounder, the
//! ground JSON format and the search strategies (breadth-first, A*, AO*) come later.
#![deny(missing_docs)]

pub mod epddl;
pub mod ground_task;
pub mod library;
pub mod policy;
pub mod search;
pub mod validate;
