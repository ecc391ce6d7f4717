//! plank's ground JSON format: export a ground task to it and import one from it.
//!
//! plank, the competition's reference toolkit, writes a ground planning task as one JSON
//! object:
//!
//! - `planning-task-info`: names and counts (`problem`, `domain`, `atoms-number` …);
//! - `language`: `atoms` (ground atoms named `predicate_arg1_arg2`, facts included) and
//!   `agents`;
//! - `facts`: the fact atoms that hold;
//! - `initial-state`: `worlds`, `relations` (per agent, each world's successor list),
//!   `labels` (each world's true atoms) and `designated`;
//! - `actions`: per ground action its `action-type`, `events`, `relations` (per observation
//!   frame, each event's successors), `designated`, `preconditions` and `effects` (per event,
//!   `null` or a postcondition per atom: plank writes p := cond ∨ (p ∧ ¬cond')) and
//!   `observability-conditions` (per agent, the condition of each frame);
//! - `goal`.
//!
//! Formulas are `"p"`, `"true"`, `"false"`, `{"connective": "and"|"or"|"imply", "formulas":
//! […]}`, `{"connective": "not", "formula": …}` and `{"modality-name": "box"|"diamond"|
//! "Kw.box"|"Kw.diamond"|"C.box"|"C.diamond", "modality-index": [agents], "formula": …}`.
//!
//! # Vocabulary of an import
//!
//! [`import`] makes every atom nullary and names it as plank does (`has-key_A`): splitting the
//! name back into a predicate and arguments would be ambiguous, since predicate and object
//! names may themselves contain `_`. [`export`] writes `pred(a, b)` as `pred_a_b`, so exporting
//! an import gives back the same names.
//!
//! # What export writes
//!
//! Object keys keep their order (actions in grounding order, as plank lists them).
//! `planning-task-info` is [`JsonTask::info`] with the names and counts set from the task, so
//! fields plank writes that delkit does not compute (`goal-modal-depth`, `goal-size`,
//! `requirements`) are kept from an import and absent from a fresh grounding. Connectives the
//! format lacks are expanded into equivalent formulas (↔ as two implications, one-of as a
//! disjunction); distributed knowledge and dynamic modalities cannot be exported.
//!
//! # Example
//!
//! ```
//! use del_plan::epddl::{ground::ground, load_task, SourceMap};
//! use del_plan::ground_json::{export, import, JsonTask};
//! let mut sources = SourceMap::new();
//! let d = sources.add("d.epddl", "(define (domain d) (:action-type-libraries basic)
//!     (:predicates (lit ?x - object))
//!     (:event e-on :parameters (?x - object) :effects (lit ?x))
//!     (:action on :parameters (?x - object)
//!         :action-type (public-ontic (e-on ?x)) :observability-conditions (default Fully)))");
//! let p = sources.add("p.epddl", "(define (problem q) (:domain d)
//!     (:objects l1) (:agents A)
//!     (:init ([C. All] (not (lit l1)))) (:goal (lit l1)))");
//! let (loaded, _) = load_task(&mut sources, d, Some(p), &[]);
//! let json = export(&JsonTask::from(ground(&loaded.unwrap()).unwrap())).unwrap();
//! assert_eq!(json["language"]["atoms"][0], "lit_l1");
//! let back = import(&json).unwrap();
//! assert_eq!(back.task.actions[0].name(), "on_l1");
//! // The extension gives the atom back its predicate and argument.
//! assert_eq!(back.task.vocab.atom_name(del_core::AtomId::new(0)).to_string(), "lit(l1)");
//! ```

mod error;
mod export;
mod formula;
mod import;
mod read;

use del_core::{AtomId, ObservabilitySemantics};
use serde_json::{Map, Value};

pub use error::{ExportError, ExportErrorKind, ImportError, ImportErrorKind};

use crate::epddl::ground::Grounding;
use crate::ground_task::GroundTask;

/// The most relation edges of an initial state [`export`] writes: the format lists every
/// edge, so a total relation over 20 000 worlds would take gigabytes.
pub const MAX_EXPORT_EDGES: usize = 1 << 24;

/// The top-level key of the `delkit` extension (see the module's documentation).
const EXTENSION: &str = "delkit";

/// The extension's name of an observability semantics.
fn semantics_name(semantics: ObservabilitySemantics) -> &'static str {
    match semantics {
        ObservabilitySemantics::AtDesignated => "at-designated",
        ObservabilitySemantics::PerWorld => "per-world",
        ObservabilitySemantics::Plank => "plank",
        // A semantics added to del-core after this was written: the nearest one delkit names.
        _ => "at-designated",
    }
}

/// The observability semantics the extension names `name`.
fn semantics_by_name(name: &str) -> Option<ObservabilitySemantics> {
    [
        ObservabilitySemantics::AtDesignated,
        ObservabilitySemantics::PerWorld,
        ObservabilitySemantics::Plank,
    ]
    .into_iter()
    .find(|&s| semantics_name(s) == name)
}

/// A ground task with what plank's format records besides it.
#[derive(Clone, Debug)]
pub struct JsonTask {
    /// The task.
    pub task: GroundTask,
    /// The fact atoms that hold (plank's `facts`).
    pub facts: Vec<AtomId>,
    /// The action type of each action (`public-ontic`), in the order of `task.actions`.
    pub action_types: Vec<String>,
    /// `planning-task-info`, as read by [`import`] or built from a grounding.
    pub info: Map<String, Value>,
}

impl From<Grounding> for JsonTask {
    fn from(grounding: Grounding) -> Self {
        let facts = grounding.true_facts.clone();
        let action_types = grounding.action_types.clone();
        Self {
            task: GroundTask::from(grounding),
            facts,
            action_types,
            info: Map::new(),
        }
    }
}

/// Writes a task in plank's ground JSON format.
///
/// # Errors
///
/// An [`ExportError`] naming the place of a formula the format cannot express, or an initial
/// state with more than [`MAX_EXPORT_EDGES`] edges.
///
/// # Complexity
///
/// Linear in the size of the task, edges of the initial state included.
pub fn export(task: &JsonTask) -> Result<Value, ExportError> {
    export::export(task)
}

/// Reads a task in plank's ground JSON format.
///
/// # Errors
///
/// An [`ImportError`] naming the JSON path of the first problem: a missing field, a value of
/// the wrong type, an undeclared or duplicate name, or a model `del-core` rejects.
///
/// # Complexity
///
/// Linear in the size of the document.
pub fn import(document: &Value) -> Result<JsonTask, ImportError> {
    import::import(document)
}

/// Reads a task from the text of a ground JSON document.
///
/// # Errors
///
/// [`ImportErrorKind::NotJson`] when the text is not JSON (with its line and column), then as
/// for [`import`].
pub fn import_str(text: &str) -> Result<JsonTask, ImportError> {
    let document: Value = serde_json::from_str(text).map_err(|e| {
        ImportError::new(
            ImportErrorKind::NotJson,
            "",
            format!("not JSON at line {} column {}: {e}", e.line(), e.column()),
        )
    })?;
    import(&document)
}
