//! Best-first search for action sequences: A* and greedy.
//!
//! # Heuristics
//!
//! A* uses h(s) = 0 if the goal holds at s and 1 otherwise. It is admissible and consistent
//! for unit action costs (a state where the goal fails needs at least one more action), so
//! the first goal generated from a state of least f is at least depth. It is weak on purpose:
//! the value of A* here is that it is exact, not that it is informed. Greedy search orders
//! states by the number of top-level goal conjuncts that fail at some designated world, which
//! is informative but not admissible; its plans can be longer than the shortest.

use super::bfs::{expand_new, sequence};
use super::space::StateSpace;
use super::{Outcome, PlannerConfig, SearchError, SearchProgress, Sequence, Stats};
use crate::ground_task::GroundTask;
use del_core::Formula;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;

/// Which priority orders the open list.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub(super) enum Weighting {
    /// f = g + h, h the admissible 0/1 heuristic.
    Astar,
    /// f = h, h the count of failing goal conjuncts.
    Greedy,
}

pub(super) fn search(
    task: &GroundTask,
    config: PlannerConfig,
    weighting: Weighting,
    progress: Option<Arc<SearchProgress>>,
) -> Result<(Outcome<Sequence>, Stats), SearchError> {
    let mut space = StateSpace::new(task, config).with_progress(progress);
    if let Some(reason) = space.exceeded() {
        return Ok((Outcome::Stopped(reason), space.finish()));
    }
    if space.is_goal(0)? {
        return Ok((Outcome::Solved(sequence(&space, &[], 0)), space.finish()));
    }
    if space.dead_end(false) {
        return Ok((Outcome::Unsolvable, space.finish()));
    }
    let conjuncts: Vec<Formula> = match &task.goal {
        Formula::And(parts) => parts.clone(),
        other => vec![other.clone()],
    };
    let mut parent: Vec<(usize, usize)> = vec![(usize::MAX, usize::MAX)];
    let mut depth: Vec<usize> = vec![0];
    let mut closed: Vec<bool> = vec![false];
    // Ties are broken by the order of insertion, so the search is deterministic.
    let mut open = BinaryHeap::new();
    let mut counter = 0usize;
    open.push(Reverse((
        priority(weighting, 0, 1, &conjuncts, &mut space, 0)?,
        counter,
        0usize,
    )));
    while let Some(Reverse((_, _, state))) = open.pop() {
        if closed[state] {
            continue;
        }
        closed[state] = true;
        if let Some(reason) = space.exceeded() {
            return Ok((Outcome::Stopped(reason), space.finish()));
        }
        let found = expand_new(&mut space, state, &mut parent, |space, next| {
            depth.push(depth[state] + 1);
            closed.push(false);
            if space.is_goal(next)? {
                return Ok(true);
            }
            counter += 1;
            let f = priority(weighting, depth[next], 1, &conjuncts, space, next)?;
            open.push(Reverse((f, counter, next)));
            Ok(false)
        })?;
        if let Some(goal) = found {
            return Ok((
                Outcome::Solved(sequence(&space, &parent, goal)),
                space.finish(),
            ));
        }
        if let Some(reason) = space.exceeded() {
            return Ok((Outcome::Stopped(reason), space.finish()));
        }
        space.report(|| depth[state]);
    }
    Ok((Outcome::Unsolvable, space.finish()))
}

/// The priority of a non-goal state at depth `g`.
fn priority(
    weighting: Weighting,
    g: usize,
    admissible_h: usize,
    conjuncts: &[Formula],
    space: &mut StateSpace<'_>,
    state: usize,
) -> Result<usize, SearchError> {
    Ok(match weighting {
        Weighting::Astar => g + admissible_h,
        Weighting::Greedy => {
            let mut failing = 0;
            for conjunct in conjuncts {
                if !space.satisfies(state, conjunct)? {
                    failing += 1;
                }
            }
            failing
        }
    })
}
