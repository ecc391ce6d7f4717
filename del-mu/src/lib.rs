//! A μ-calculus evaluator over grid cells × the worlds of a `del-core` model.
//!
//! The report's route (Section 7) is the least fixed point
//! W = μZ. (dock ∨ (Safe ∧ ◇Z)), Safe = free ∨ ⋁_t (t ∧ K_carrier open(t)), evaluated at
//! every (cell, world) pair. This crate evaluates any such formula exactly, and fast:
//!
//! - [`MuFormula`] is the language (atoms over grid layers, ¬ over closed subformulas, ∧, ∨,
//!   ◇ and □ over grid moves, μ and ν with nesting and alternation, K_a and D_G over the
//!   worlds of a model), with a builder API, a text syntax ([`parse()`]) and a printer.
//! - [`Domain`] holds the grid size, the model and the atoms: grid layers, per-world layers
//!   and epistemic atoms (a del-core formula, one bit per world).
//! - [`reference::evaluate`] is plain Kleene iteration, the oracle;
//!   [`Evaluator::evaluate`] computes the same result by semi-naive propagation over bit
//!   planes.
//! - [`MuResult`] gives the region per world, the Kleene stage of each cell, the iteration
//!   count, witness routes and [`MuResult::verify`].
//!
//! # Example
//!
//! ```
//! use del_mu::{parse, Config, Domain, Evaluator, GridLayer};
//!
//! // A 6 × 3 floor with a wall at x = 2 open only at y = 2; the dock at (0, 0).
//! let mut d = Domain::new(6, 3).unwrap();
//! d.add_layer("dock", GridLayer::from_fn(6, 3, |x, y| (x, y) == (0, 0))).unwrap();
//! d.add_layer("free", GridLayer::from_fn(6, 3, |x, y| x != 2 || y == 2)).unwrap();
//! let f = parse("mu Z. dock | free & <>Z").unwrap();
//! let r = Evaluator::new(Config::new()).evaluate(&f, &d).unwrap();
//! assert_eq!(r.stage(0, 5, 0), Some(10)); // nine moves from the dock
//! assert_eq!(r.route(0, 5, 0).unwrap().len(), 10);
//! r.verify(&f, &d, &Config::new()).unwrap();
//! ```
#![deny(missing_docs)]

mod domain;
pub mod error;
mod eval;
mod grid;
mod lower;
pub mod parse;
mod planes;
mod reach;
pub mod reference;
mod result;
mod route;
mod syntax;

pub use domain::Domain;
pub use error::{MuError, MuErrorKind, ParseError, ParseErrorKind, ResultError, ResultErrorKind};
pub use eval::{Config, Evaluator};
pub use grid::{Connectivity, GridLayer};
pub use parse::parse;
pub use result::{FixedPointKind, MuResult};
pub use syntax::{is_agent_name, is_atom_name, is_var_name, MuFormula, MAX_DEPTH};
