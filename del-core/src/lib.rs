//! Dynamic epistemic logic done properly and fast: Kripke models, event models, product
//! update, knowledge operators, frame checks with a vacuity audit, and bisimulation
//! contraction.
//!
//! # Bird's-eye view
//!
//! - A [`Vocabulary`] interns agents and ground atoms; ids are `#[repr(transparent)]` newtypes
//!   ([`AgentId`], [`AtomId`], [`WorldId`], [`EventId`]).
//! - A [`KripkeModel`] (W, R, V, W_d) keeps valuations as bitsets and each agent's relation in
//!   compressed sparse rows; relations are general (not necessarily reflexive or serial).
//! - A [`Formula`] is evaluated bottom-up into a [`WorldSet`] ([`KripkeModel::extension`]).
//! - An [`EventModel`] is applied by product update ([`KripkeModel::update`]), whose result
//!   splits into outcomes by designated event ([`Update::outcomes`]).
//! - [`KripkeModel::contract`] and [`KripkeModel::canonical`] recognise equal epistemic states.
//! - [`frames`] checks seriality and S5, and audits knowledge that holds only vacuously.
//!
//! Names are chosen not to clash with the crates built on this one, so that
//! `use del_core::*;` can sit beside `use del_plan::search::*;` or `use del_mu::*;`: an
//! outcome of an update is an [`UpdateOutcome`] (a planner's result is
//! `del_plan::search::Outcome`), and an error of the formula syntax is a
//! [`FormulaParseError`] (`del_mu::ParseError` is the μ-calculus one).
//!
//! # Example
//!
//! ```
//! use del_core::{action_type::public_announcement, Formula, ModelBuilder, Vocabulary};
//! use std::sync::Arc;
//!
//! let mut v = Vocabulary::new();
//! let a = v.add_agent("a").unwrap();
//! let p = v.add_atom("p", &[]).unwrap();
//! let v = Arc::new(v);
//! let mut b = ModelBuilder::new(v.clone());
//! let w0 = b.add_world([p]);
//! let w1 = b.add_world([]);
//! b.add_class(a, &[w0, w1]);
//! b.designate(w0);
//! let m = b.build().unwrap();
//! let knows_p = Formula::knows(a, Formula::atom(p));
//! assert!(!m.satisfies(&knows_p).unwrap());
//!
//! let announce_p = public_announcement("announce_p", v, Formula::atom(p)).unwrap();
//! let after = m.update(&announce_p).unwrap().expect("p holds, so it can be announced");
//! assert!(after.model.satisfies(&knows_p).unwrap());
//! assert_eq!(after.model.num_worlds(), 1);
//! ```
#![deny(missing_docs)]

pub mod action_type;
pub mod bisim;
mod blame;
mod check;
mod distributed;
mod dot;
pub mod error;
mod event;
mod formula;
pub mod frames;
mod ids;
mod model;
mod packed;
pub mod parse;
pub mod puzzles;
pub mod reference;
mod rename;
#[cfg(feature = "serde")]
pub mod serial;
mod sets;
mod small;
pub mod table;
mod union_find;
mod update;
mod vocab;
mod wellformed;

pub use action_type::{ActionKind, ActionType, Observer, ObserverRule, Visibility};
pub use bisim::{maximal_bisimulation, preserving_bisimulation, CanonicalState, Partition};
pub use blame::{UnfoundedKnowledge, Unfoundedness};
pub use distributed::DistributedGroups;
pub use error::{
    CheckError, CheckErrorKind, EventError, EventErrorKind, FormulaParseError,
    FormulaParseErrorKind, ModelError, ModelErrorKind, VocabError, VocabErrorKind,
};
pub use event::{Event, EventModel, EventModelBuilder, Frame, Observability};
pub use formula::{Formula, Group};
pub use frames::{EmptyRelation, FrameProperties, Guard, VacuousKnowledge};
pub use ids::{AgentId, AtomId, EventId, FrameId, WorldId};
pub use model::{KripkeModel, ModelBuilder, Relation, Valuations};
pub use packed::{
    PackedAction, PackedCache, PackedRef, PackedState, PackedUpdate, PreparedPacked, RenameCache,
    PACKED_MAX_WORLDS,
};
pub use sets::{DenseId, EventSet, IdSet, WorldSet};
pub use table::{
    trace, AtomFamily, KnowledgeRow, KnowledgeTable, TraceError, TraceStep, Viewpoint,
};
pub use update::{
    Applicability, ObservabilitySemantics, PreparedModel, Update, UpdateConfig, UpdateOutcome,
};
pub use vocab::{AtomName, Vocabulary};
pub use wellformed::{check_formula, MAX_FORMULA_DEPTH};

// The README's Rust examples are compiled and run as doc tests of del-plan, which depends on
// this crate: one of them uses del-plan.
