//! A ground planning task: the interface between the EPDDL front end (or any other source of
//! event models) and the planners.

use del_core::{EventModel, Formula, KripkeModel, UpdateConfig, Vocabulary};
use std::sync::Arc;

/// A ground epistemic planning task: an initial epistemic state, ground actions as event
/// models, and a goal that must hold at every designated world.
#[derive(Clone, Debug)]
pub struct GroundTask {
    /// The domain's name.
    pub domain: String,
    /// The problem's name.
    pub problem: String,
    /// The vocabulary every model and formula of the task is over.
    pub vocab: Arc<Vocabulary>,
    /// The ground actions, in grounding order (the planners break ties by this order).
    pub actions: Vec<Arc<EventModel>>,
    /// The initial state.
    pub initial: KripkeModel,
    /// The goal.
    pub goal: Formula,
    /// How actions are applied (conditional observability).
    pub update: UpdateConfig,
}

impl GroundTask {
    /// A task with the default update semantics.
    #[must_use]
    pub fn new(
        domain: impl Into<String>,
        problem: impl Into<String>,
        initial: KripkeModel,
        actions: Vec<Arc<EventModel>>,
        goal: Formula,
    ) -> Self {
        Self {
            domain: domain.into(),
            problem: problem.into(),
            vocab: initial.vocab().clone(),
            actions,
            initial,
            goal,
            update: UpdateConfig::new(),
        }
    }

    /// The index of the action called `name`.
    #[must_use]
    pub fn action_index(&self, name: &str) -> Option<usize> {
        self.actions.iter().position(|a| a.name() == name)
    }
}

impl From<crate::epddl::ground::Grounding> for GroundTask {
    fn from(grounding: crate::epddl::ground::Grounding) -> Self {
        Self {
            domain: grounding.domain,
            problem: grounding.problem,
            vocab: grounding.vocab,
            actions: grounding.actions,
            initial: grounding.initial,
            goal: grounding.goal,
            update: UpdateConfig::new(),
        }
    }
}
