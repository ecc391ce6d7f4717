//! Breadth-first search for a shortest action sequence.

use super::space::StateSpace;
use super::{Outcome, PlannerConfig, SearchError, Sequence, Stats};
use crate::ground_task::GroundTask;
use std::collections::VecDeque;

/// Breadth-first search over canonical states, testing the goal when a state is first
/// generated (with unit costs the first goal generated is at least depth).
///
/// # Complexity
///
/// One product update, contraction and canonicalisation per (state, applicable action) pair,
/// over the states within the plan's depth; one stored canonical state per distinct state.
pub(super) fn search(
    task: &GroundTask,
    config: PlannerConfig,
) -> Result<(Outcome<Sequence>, Stats), SearchError> {
    let mut space = StateSpace::new(task, config);
    if space.is_goal(0)? {
        return Ok((Outcome::Solved(sequence(task, &[], 0)), space.finish()));
    }
    // parent[t] = (state it was first reached from, action that reached it).
    let mut parent: Vec<(usize, usize)> = vec![(usize::MAX, usize::MAX)];
    let mut queue = VecDeque::from([0usize]);
    while let Some(state) = queue.pop_front() {
        if let Some(reason) = space.exceeded() {
            return Ok((Outcome::Stopped(reason), space.finish()));
        }
        space.stats.expansions += 1;
        for (action, update) in space.updates_at(state)?.iter().enumerate() {
            let Some(update) = update else {
                continue;
            };
            let next = space.intern_whole(update);
            if next < parent.len() {
                continue;
            }
            parent.push((state, action));
            if space.is_goal(next)? {
                return Ok((
                    Outcome::Solved(sequence(task, &parent, next)),
                    space.finish(),
                ));
            }
            queue.push_back(next);
        }
    }
    Ok((Outcome::Unsolvable, space.finish()))
}

/// The actions along the parent links from state 0 to `end`.
pub(super) fn sequence(task: &GroundTask, parent: &[(usize, usize)], end: usize) -> Sequence {
    let mut actions = Vec::new();
    let mut at = end;
    while at != 0 {
        let (from, action) = parent[at];
        actions.push(action);
        at = from;
    }
    actions.reverse();
    Sequence {
        names: actions
            .iter()
            .map(|&a| task.actions[a].name().to_owned())
            .collect(),
        actions,
    }
}
