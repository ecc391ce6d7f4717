//! Strict goals that no plan can reach: a goal that demands an agent's knowledge at the
//! designated worlds, in a task where that agent considers no world possible at any of them.
//!
//! Product update gives a pair (w, e) only successors (v, f) with v a successor of w, so an
//! agent that considers no world possible at w considers none at any world made from w; the
//! designated worlds of every reachable state (and of every outcome) are made from designated
//! worlds, and contraction keeps whether a world has successors. So the agent's relation stays
//! empty at the designated worlds of every state the task can reach, and in strict semantics,
//! where knowledge must not be vacuous, a goal that needs it never holds.

use crate::ground_task::GroundTask;
use del_core::frames::seriality_demanded;
use del_core::{AgentId, Guard};

/// Why a task is unsolvable in strict semantics before any search.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct DeadEnd {
    /// An agent whose knowledge the goal needs at the designated worlds, and whose relation is
    /// empty at all of them.
    pub agent: AgentId,
}

/// The reason `task` is unsolvable in strict semantics whatever the actions, if this
/// analysis finds one (`None` says nothing either way).
///
/// # Example
///
/// Selective-Communication's problem 1 gives agent B no relation, and its goal is
/// `[C. All] (info)`: in strict semantics it is a dead end from the start.
#[must_use]
pub fn strict_dead_end(task: &GroundTask) -> Option<DeadEnd> {
    let model = &task.initial;
    seriality_demanded(&task.goal, Guard::Truthful, task.vocab.num_agents())
        .into_iter()
        .find(|&a| {
            model
                .designated()
                .iter()
                .all(|w| model.successors(a, w).is_empty())
        })
        .map(|agent| DeadEnd { agent })
}
