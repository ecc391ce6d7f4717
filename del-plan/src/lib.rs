//! EPDDL front end and epistemic planners over `del-core` models.
//!
//! - [`epddl`]: the EPDDL lexer, error-tolerant parser, AST, diagnostics, type checker and
//!   grounder ([`epddl::ground::ground`]), which turns a task into a vocabulary, an initial
//!   Kripke model, one event model per ground action and a goal;
//! - [`library`]: the built-in action-type libraries `basic` and `intermediate`;
//! - [`ground_task`]: a ground planning task independent of EPDDL;
//! - [`ground_json`]: plank's ground JSON format, export and import;
//! - [`search`]: the planners (breadth-first, A*, greedy best-first, AO*) over ground tasks;
//! - [`policy`] and [`validate`]: plans and policies, and their validation.
#![deny(missing_docs)]

pub mod epddl;
pub mod ground_json;
pub mod ground_task;
pub mod library;
pub mod policy;
pub mod search;
pub mod validate;
