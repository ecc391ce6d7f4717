//! Symmetry reduction: the automorphisms of a ground task (permutations of its agents and
//! objects that map the initial state, the actions and the goal to themselves, found from
//! the task's structure and verified exactly, see [`group`]), and states mapped to a
//! representative of their orbit, so that a search stores one state per orbit.
//!
//! # Soundness
//!
//! For an automorphism g of the task, a state s and an action a, the successor of g·s by
//! g·a is g applied to the successor of s by a, outcome by outcome, and the goal holds at
//! g·s exactly when it holds at s. So s and g·s have the same plans up to g: the same
//! shortest length, the same least policy depth and size. A search may therefore store
//! g·s in place of s, and at a state that g fixes it need apply only one action of each
//! orbit of actions under g. The plan found over representatives is mapped back to the real
//! actions by composing, along its branches, the permutations that made each representative
//! ([`Relabelling`]); the mapped plan is an ordinary plan of the task and validates on the
//! uncontracted models.
//!
//! # Representatives
//!
//! A state's units are given signatures by colour refinement of its model (worlds coloured
//! by their designation and the colours of their true atoms, refined once by the colours of the
//! worlds each agent considers possible, an agent's colour being its block and position
//! only); the units of each block are sorted by signature and the state renamed so. Two
//! states of one orbit whose units the signatures tell apart get the same representative;
//! where signatures tie without a symmetry behind the tie, two states of one orbit may keep
//! two representatives (a duplicate missed, never a wrong merge: every renaming applied is
//! an automorphism).

mod fixed;
mod group;
mod points;
mod rename;
mod signature;

use crate::ground_task::GroundTask;
use del_core::{DistributedGroups, KripkeModel, PackedRef, RenameCache};
use group::{swap, Checker, Group};
use points::Points;
use rename::Renaming;
use rustc_hash::FxHashMap;
use signature::{mix, spread, unit_signature, Colours, SignatureScratch};
use std::sync::Arc;

pub(crate) use signature::View;

/// The permutation of a task's points that mapped a state to its representative (opaque;
/// composed along a plan to map its actions back).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Relabelling(Arc<[u32]>);

impl Relabelling {
    fn image(&self, point: usize) -> usize {
        self.0[point] as usize
    }
}

/// The symmetries of a task that a search reduces by.
#[derive(Debug)]
pub struct Symmetry {
    points: Points,
    group: Group,
    /// What the signatures are made from.
    colours: Colours,
    /// For each block and each pair of its units (i < j, in `pair_index` order), the image
    /// of every action under the swap of the two units.
    swaps: Vec<Vec<Vec<u32>>>,
    /// The same swaps as renamings of atoms and agents.
    swap_renamings: Vec<Vec<Renaming>>,
    /// The structural key of every action, for mapping actions by a relabelling.
    checker_keys: FxHashMap<String, usize>,
    keep: DistributedGroups,
}

/// The buffers of symmetry reduction, one per thread that computes successors: the
/// signatures' buffers, a packed renaming's, and the renamings of the relabellings met so
/// far (a search meets few distinct ones, and building one looks every atom up).
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    signature: SignatureScratch,
    rename: RenameCache,
    renamings: FxHashMap<Relabelling, Arc<Renaming>>,
}

/// How many renamings a [`Scratch`] keeps before it starts afresh.
const RENAMINGS_KEPT: usize = 4096;

impl Symmetry {
    /// The symmetries of `task` whose states are contracted keeping `keep`, or `None` when
    /// no two units of the task are interchangeable.
    #[must_use]
    pub(crate) fn of(task: &GroundTask, keep: &DistributedGroups) -> Option<Self> {
        let points = Points::of(task);
        let checker = Checker::new(task, &points, keep)?;
        let group = Group::find(task, &points, &checker);
        if group.blocks.is_empty() {
            return None;
        }
        let mut colour: Vec<u64> = (0..points.len).map(|p| mix(1, p as u64)).collect();
        for (b, block) in group.blocks.iter().enumerate() {
            for unit in block {
                for (position, &p) in unit.iter().enumerate() {
                    colour[p] = mix(mix(2, b as u64), position as u64);
                }
            }
        }
        let atom = points
            .atoms
            .iter()
            .map(|(predicate, args)| {
                spread(
                    args.iter()
                        .fold(mix(3, *predicate as u64), |h, &x| mix(h, colour[x])),
                )
            })
            .collect();
        let agent = points.of_agent.iter().map(|&p| colour[p]).collect();
        let colours = Colours::new(colour, atom, agent, points.agent.clone(), &points.atoms);
        let mut swaps = Vec::new();
        let mut swap_renamings = Vec::new();
        for block in &group.blocks {
            let stars: Vec<Vec<u32>> = block[1..]
                .iter()
                .map(|unit| {
                    checker
                        .automorphism(&swap(points.len, &block[0], unit))
                        .expect("every star swap of a block was verified")
                })
                .collect();
            let mut pairs = Vec::new();
            let mut renamings = Vec::new();
            for i in 0..block.len() {
                for j in i + 1..block.len() {
                    pairs.push(pair_swap(&stars, i, j));
                    renamings.push(
                        points
                            .renaming(&swap(points.len, &block[i], &block[j]))
                            .expect("a swap within a block is verified"),
                    );
                }
            }
            swaps.push(pairs);
            swap_renamings.push(renamings);
        }
        let checker_keys = checker.into_keys();
        Some(Self {
            points,
            group,
            colours,
            swaps,
            swap_renamings,
            checker_keys,
            keep: keep.clone(),
        })
    }

    /// The blocks of interchangeable units, as the points' names would print them: for
    /// statistics and tests (each unit a list of point numbers).
    #[must_use]
    pub fn blocks(&self) -> &[Vec<Vec<usize>>] {
        &self.group.blocks
    }

    /// The renaming that maps `state` to its representative, or `None` if `state` is its
    /// own representative.
    pub(crate) fn representative(
        &self,
        state: View<'_>,
        scratch: &mut Scratch,
    ) -> Option<Relabelling> {
        self.colours.signatures(state, &mut scratch.signature);
        let signature = &scratch.signature.point;
        let mut image: Option<Vec<u32>> = None;
        let mut order: Vec<(u64, usize)> = Vec::new();
        for block in &self.group.blocks {
            order.clear();
            order.extend((0..block.len()).map(|u| (unit_signature(&block[u], signature), u)));
            order.sort_unstable();
            if order.iter().enumerate().all(|(slot, &(_, u))| slot == u) {
                continue;
            }
            let image =
                image.get_or_insert_with(|| (0..self.points.len as u32).collect::<Vec<u32>>());
            // The unit of rank k goes to slot k.
            for (slot, &(_, u)) in order.iter().enumerate() {
                for (&from, &to) in block[u].iter().zip(&block[slot]) {
                    image[from] = to as u32;
                }
            }
        }
        image.map(|image| Relabelling(image.into()))
    }

    /// `model` renamed by `relabelling`.
    pub(crate) fn apply(&self, model: &KripkeModel, relabelling: &Relabelling) -> KripkeModel {
        let renaming = self.renaming(relabelling);
        model
            .renamed(&renaming.atoms, &renaming.agents)
            .expect("a relabelling renames within the vocabulary")
    }

    /// Appends to `out` the packed canonical form of `state` renamed by `relabelling`.
    pub(crate) fn apply_packed(
        &self,
        state: PackedRef<'_>,
        relabelling: &Relabelling,
        scratch: &mut Scratch,
        out: &mut Vec<u64>,
    ) {
        if scratch.renamings.len() >= RENAMINGS_KEPT {
            scratch.renamings.clear();
        }
        let renaming = scratch
            .renamings
            .entry(relabelling.clone())
            .or_insert_with(|| Arc::new(self.renaming(relabelling)));
        state
            .renamed_into(
                &renaming.atoms,
                &renaming.agents,
                &self.keep,
                &mut scratch.rename,
                out,
            )
            .expect("a relabelling renames within the vocabulary");
    }

    fn renaming(&self, relabelling: &Relabelling) -> Renaming {
        let image: Vec<usize> = (0..self.points.len).map(|p| relabelling.image(p)).collect();
        self.points
            .renaming(&image)
            .expect("a relabelling is a product of verified swaps")
    }

    /// The actions a search may skip at `state` (a stored representative): every action
    /// that is the image of an earlier one under a permutation of units that fixes `state`
    /// (their successors are images of one another, so equal after contraction and
    /// relabelling).
    ///
    /// The permutations tried are those of units with equal signatures (only they can fix
    /// the state), each checked exactly (see [`fixed`]). For a run of k ≥ 3 tied units, the
    /// swap of the first two and the cycle through all of them are tried first: they
    /// generate every permutation of the run, so when both fix the state, so does every swap
    /// of two of its units, at the cost of two checks instead of k − 1. Otherwise the swaps
    /// of neighbours in the run are checked one by one.
    pub(crate) fn symmetric_actions(
        &self,
        state: View<'_>,
        num_actions: usize,
        scratch: &mut Scratch,
    ) -> Vec<bool> {
        self.colours.signatures(state, &mut scratch.signature);
        let mut orbit = UnionFind::new(num_actions);
        let mut any = false;
        let mut stabiliser = fixed::Stabiliser::new(state, &self.keep);
        let mut order: Vec<(u64, usize)> = Vec::new();
        for (b, block) in self.group.blocks.iter().enumerate() {
            let signature = &scratch.signature.point;
            order.clear();
            order.extend((0..block.len()).map(|u| (unit_signature(&block[u], signature), u)));
            order.sort_unstable();
            for run in order.chunk_by(|x, y| x.0 == y.0) {
                if run.len() < 2 {
                    continue;
                }
                let units: Vec<usize> = run.iter().map(|&(_, u)| u).collect();
                let pair = |i: usize| {
                    let (u, v) = (units[i], units[i + 1]);
                    pair_index(block.len(), u.min(v), u.max(v))
                };
                let first = stabiliser.fixes(&self.swap_renamings[b][pair(0)], &mut scratch.rename);
                let whole_run = first
                    && units.len() > 2
                    && stabiliser.fixes(&self.cycle_renaming(block, &units), &mut scratch.rename);
                for i in 0..units.len() - 1 {
                    let fixed = if i == 0 || whole_run {
                        first
                    } else {
                        stabiliser.fixes(&self.swap_renamings[b][pair(i)], &mut scratch.rename)
                    };
                    if !fixed {
                        continue;
                    }
                    for (a, &image) in self.swaps[b][pair(i)].iter().enumerate() {
                        orbit.union(a, image as usize);
                        any = true;
                    }
                }
            }
        }
        if !any {
            return vec![false; num_actions];
        }
        (0..num_actions).map(|a| orbit.find(a) != a).collect()
    }

    /// The renaming of the cycle that maps unit `units[k]` of `block` to `units[k + 1]`,
    /// the last to the first.
    fn cycle_renaming(&self, block: &[Vec<usize>], units: &[usize]) -> Renaming {
        let mut image: Vec<usize> = (0..self.points.len).collect();
        for (k, &u) in units.iter().enumerate() {
            let next = units[(k + 1) % units.len()];
            for (&from, &to) in block[u].iter().zip(&block[next]) {
                image[from] = to;
            }
        }
        self.points
            .renaming(&image)
            .expect("a permutation of a block's units is a product of verified swaps")
    }

    /// The relabelling that applies `before`, then `after` (`None` is the identity).
    #[must_use]
    pub(crate) fn compose(
        &self,
        before: Option<&Relabelling>,
        after: Option<&Relabelling>,
    ) -> Option<Relabelling> {
        match (before, after) {
            (None, None) => None,
            (Some(r), None) | (None, Some(r)) => Some(r.clone()),
            (Some(b), Some(a)) => Some(Relabelling(
                (0..self.points.len)
                    .map(|p| a.0[b.image(p)])
                    .collect::<Vec<u32>>()
                    .into(),
            )),
        }
    }

    /// The action of the real task that `action` of a representative stands for, where the
    /// representative is `relabelling` applied to the real state: the image of `action`
    /// under the inverse of `relabelling`.
    pub(crate) fn real_action(
        &self,
        task: &GroundTask,
        relabelling: Option<&Relabelling>,
        action: usize,
    ) -> usize {
        let Some(relabelling) = relabelling else {
            return action;
        };
        let mut inverse = vec![0usize; self.points.len];
        for p in 0..self.points.len {
            inverse[relabelling.image(p)] = p;
        }
        let renaming = self
            .points
            .renaming(&inverse)
            .expect("a relabelling is a product of verified swaps");
        let key = renaming
            .action_key(&task.actions[action])
            .expect("the task's actions have keys");
        *self
            .checker_keys
            .get(&key)
            .expect("an automorphism maps actions to actions")
    }
}

/// The index of the pair (i, j), i < j, among the pairs of `len` units in lexicographic
/// order.
fn pair_index(len: usize, i: usize, j: usize) -> usize {
    i * len - i * (i + 1) / 2 + (j - i - 1)
}

/// The action images of the swap of units `i` and `j` of a block, from the swaps of unit 0
/// with each other unit (`stars[k - 1]` swaps 0 and k): (i j) = (0 i)(0 j)(0 i).
fn pair_swap(stars: &[Vec<u32>], i: usize, j: usize) -> Vec<u32> {
    let star = |k: usize, a: u32| if k == 0 { a } else { stars[k - 1][a as usize] };
    if i == 0 {
        return stars[j - 1].clone();
    }
    (0..stars[0].len() as u32)
        .map(|a| star(i, star(j, star(i, a))))
        .collect()
}

/// A union-find over action indices, smallest index as each class's representative.
struct UnionFind {
    parent: Vec<usize>,
}

impl UnionFind {
    fn new(len: usize) -> Self {
        Self {
            parent: (0..len).collect(),
        }
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.parent[ra.max(rb)] = ra.min(rb);
        }
    }
}
