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
    if space.dead_end() {
        return Ok((Outcome::Unsolvable, space.finish()));
    }
    // parent[t] = (state it was first reached from, action that reached it).
    let mut parent: Vec<(usize, usize)> = vec![(usize::MAX, usize::MAX)];
    let mut queue = VecDeque::from([0usize]);
    while let Some(state) = queue.pop_front() {
        if let Some(reason) = space.exceeded() {
            return Ok((Outcome::Stopped(reason), space.finish()));
        }
        let found = expand_new(&mut space, state, &mut parent, |space, next| {
            if space.is_goal(next)? {
                return Ok(true);
            }
            queue.push_back(next);
            Ok(false)
        })?;
        if let Some(goal) = found {
            return Ok((
                Outcome::Solved(sequence(task, &parent, goal)),
                space.finish(),
            ));
        }
    }
    Ok((Outcome::Unsolvable, space.finish()))
}

/// Expands `state` for a sequential planner: applies every action in order (the state is
/// prepared once for all of them), interns each whole result, records the parent link of each
/// state met for the first time and hands it to `visit`, which says whether to stop there.
/// Returns the state `visit` stopped at.
pub(super) fn expand_new(
    space: &mut StateSpace<'_>,
    state: usize,
    parent: &mut Vec<(usize, usize)>,
    mut visit: impl FnMut(&mut StateSpace<'_>, usize) -> Result<bool, SearchError>,
) -> Result<Option<usize>, SearchError> {
    space.stats.expansions += 1;
    let mut found = None;
    space.expand(state, false, |space, applied| {
        let next = applied.whole;
        if next < parent.len() {
            return Ok(false);
        }
        parent.push((state, applied.action));
        if visit(space, next)? {
            found = Some(next);
            return Ok(true);
        }
        Ok(false)
    })?;
    Ok(found)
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
