//! Finding the symmetries of a ground task: blocks of interchangeable units of points, each
//! swap of two units checked exactly to map the initial state, the goal and the set of
//! actions to themselves.
//!
//! # What is found
//!
//! A *unit* is a point (agent or object) together with its *partners*: the points it shares
//! an atom with that is true at every initial world (a scout and the bay it covers). A
//! *block* is a list of units of the same shape such that swapping the first unit with any
//! other, position by position, is an automorphism of the task. The swaps of the first unit
//! with each other one generate the full symmetric group of the block (star transpositions
//! generate it), and blocks share no point, so every permutation of units within blocks is
//! an automorphism: the group the search reduces by is the product of the blocks' symmetric
//! groups, a subgroup of the task's automorphism group.
//!
//! Candidates come from the task's structure only: two points are tried as a swap when they
//! are of the same kind (both agents or both objects, named by the same predicates at the
//! same argument positions). Names play no part, and every candidate is verified:
//!
//! - the goal's image is the goal (up to the order of conjuncts and disjuncts);
//! - every action's image is an action of the task (the same events, preconditions,
//!   postconditions, frames, designated events and observability, up to that order);
//! - the initial state's image is the initial state (its canonical form is fixed, so the
//!   image is bisimilar).
//!
//! Then for every automorphism g and state s, the task from g·s is the image of the task
//! from s, and a plan from s maps to a plan from g·s action by action.

use super::fixed::Stabiliser;
use super::points::Points;
use super::rename::{action_key, normal};
use super::signature::View;
use crate::ground_task::GroundTask;
use del_core::{DistributedGroups, RenameCache};
use rustc_hash::FxHashMap;

/// The verified symmetric structure of a task.
#[derive(Debug)]
pub(super) struct Group {
    /// Each block: its units, each a list of points aligned position by position.
    pub(super) blocks: Vec<Vec<Vec<usize>>>,
}

/// Checks candidate point permutations against a task.
pub(super) struct Checker<'t> {
    task: &'t GroundTask,
    points: &'t Points,
    keep: &'t DistributedGroups,
    goal: String,
    keys: FxHashMap<String, usize>,
    initial: del_core::CanonicalState,
}

impl<'t> Checker<'t> {
    /// A checker for `task`, or `None` when an action's key cannot be built (a dynamic
    /// modality over an event model) or two actions are identical but for their names.
    pub(super) fn new(
        task: &'t GroundTask,
        points: &'t Points,
        keep: &'t DistributedGroups,
    ) -> Option<Self> {
        let mut keys = FxHashMap::default();
        for (i, action) in task.actions.iter().enumerate() {
            if keys.insert(action_key(action)?, i).is_some() {
                return None;
            }
        }
        Some(Self {
            task,
            points,
            keep,
            goal: normal(&task.goal),
            keys,
            initial: task.initial.canonical_preserving(keep),
        })
    }

    /// The index of the action that is the image of each action under `image`, if `image`
    /// (a permutation of points) is an automorphism of the task.
    pub(super) fn automorphism(&self, image: &[usize]) -> Option<Vec<u32>> {
        let renaming = self.points.renaming(image)?;
        if normal(&renaming.formula(&self.task.goal)?) != self.goal {
            return None;
        }
        let mut hit = vec![false; self.task.actions.len()];
        let mut actions = Vec::with_capacity(self.task.actions.len());
        for action in &self.task.actions {
            let j = *self.keys.get(&renaming.action_key(action)?)?;
            if std::mem::replace(&mut hit[j], true) {
                return None;
            }
            actions.push(u32::try_from(j).ok()?);
        }
        // The renaming maps the initial state to a bisimilar one exactly when it fixes its
        // canonical form.
        Stabiliser::new(View::Model(self.initial.model()), self.keep)
            .fixes(&renaming, &mut RenameCache::new())
            .then_some(actions)
    }

    /// The actions by their structural keys.
    pub(super) fn into_keys(self) -> FxHashMap<String, usize> {
        self.keys
    }
}

impl Group {
    /// The blocks of `task`'s points (see the module's documentation). `checker` verifies
    /// each candidate.
    pub(super) fn find(task: &GroundTask, points: &Points, checker: &Checker<'_>) -> Self {
        let kinds = kinds(points);
        let partners = partners(task, points);
        let mut used = vec![false; points.len];
        let mut blocks = Vec::new();
        for anchor in 0..points.len {
            if used[anchor] {
                continue;
            }
            let anchor_unit = unit(anchor, &partners[anchor], &used);
            let Some(anchor_unit) = anchor_unit else {
                continue;
            };
            let mut block = vec![anchor_unit.clone()];
            let mut taken = used.clone();
            for &p in &anchor_unit {
                taken[p] = true;
            }
            for other in anchor + 1..points.len {
                if taken[other] || kinds[other] != kinds[anchor] {
                    continue;
                }
                // The plain swap first, then the swap that carries the partners along.
                let plain = vec![other];
                let shaped = unit(other, &partners[other], &taken)
                    .filter(|u| shape(u, &kinds) == shape(&anchor_unit, &kinds));
                let single = vec![anchor];
                let tries = [
                    (single.clone(), plain),
                    (anchor_unit.clone(), shaped.unwrap_or_default()),
                ];
                for (mine, theirs) in tries {
                    if theirs.is_empty() || mine.len() != theirs.len() {
                        continue;
                    }
                    if block.len() > 1 && mine.len() != block[0].len() {
                        continue;
                    }
                    if checker
                        .automorphism(&swap(points.len, &mine, &theirs))
                        .is_some()
                    {
                        if block.len() == 1 {
                            block[0] = mine;
                        }
                        for &p in &theirs {
                            taken[p] = true;
                        }
                        block.push(theirs);
                        break;
                    }
                }
            }
            if block.len() > 1 {
                for unit in &block {
                    for &p in unit {
                        used[p] = true;
                    }
                }
                blocks.push(block);
            }
        }
        Self { blocks }
    }
}

/// The permutation of `len` points that swaps `a` and `b` position by position.
pub(super) fn swap(len: usize, a: &[usize], b: &[usize]) -> Vec<usize> {
    let mut image: Vec<usize> = (0..len).collect();
    for (&x, &y) in a.iter().zip(b) {
        image[x] = y;
        image[y] = x;
    }
    image
}

/// A point's kind: whether it is an agent, and the (predicate, position) pairs at which
/// atoms name it, sorted.
fn kinds(points: &Points) -> Vec<(bool, Vec<(usize, usize)>)> {
    let mut occurs: Vec<Vec<(usize, usize)>> = vec![Vec::new(); points.len];
    for (predicate, args) in &points.atoms {
        for (position, &x) in args.iter().enumerate() {
            occurs[x].push((*predicate, position));
        }
    }
    occurs
        .into_iter()
        .enumerate()
        .map(|(x, mut o)| {
            o.sort_unstable();
            o.dedup();
            (points.agent[x].is_some(), o)
        })
        .collect()
}

/// The kinds of a unit's points, in order.
fn shape<'k>(
    unit: &[usize],
    kinds: &'k [(bool, Vec<(usize, usize)>)],
) -> Vec<&'k (bool, Vec<(usize, usize)>)> {
    unit.iter().map(|&p| &kinds[p]).collect()
}

/// The unit of `point`: itself, then its partners that are not taken; `None` if the point
/// itself is.
fn unit(point: usize, partners: &[usize], taken: &[bool]) -> Option<Vec<usize>> {
    if taken[point] {
        return None;
    }
    let mut unit = vec![point];
    unit.extend(
        partners
            .iter()
            .copied()
            .filter(|&p| !taken[p] && p != point),
    );
    Some(unit)
}

/// Each point's partners: the other points of atoms true at every initial world, in the
/// order of those atoms.
fn partners(task: &GroundTask, points: &Points) -> Vec<Vec<usize>> {
    let initial = &task.initial;
    let mut partners = vec![Vec::new(); points.len];
    for p in task.vocab.atoms() {
        if !initial.worlds().all(|w| initial.holds_atom(w, p)) {
            continue;
        }
        let args = &points.atoms[p.index()].1;
        for &x in args {
            for &y in args {
                if x != y && !partners[x].contains(&y) {
                    partners[x].push(y);
                }
            }
        }
    }
    partners
}
