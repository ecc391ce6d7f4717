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

mod group;
mod points;
mod rename;

use crate::ground_task::GroundTask;
use del_core::{DistributedGroups, KripkeModel};
use group::{swap, Checker, Group};
use points::Points;
use rename::Renaming;
use std::sync::Arc;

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
    /// Each point's colour for the signatures: its block and position in its unit, or its
    /// own number for a point no symmetry moves.
    colour: Vec<u64>,
    /// Each atom's initial colour: its predicate and its arguments' colours.
    atom_colour: Vec<u64>,
    /// Each agent's colour.
    agent_colour: Vec<u64>,
    /// For each block and each pair of its units (i < j, in `pair_index` order), the image
    /// of every action under the swap of the two units.
    swaps: Vec<Vec<Vec<u32>>>,
    /// The structural key of every action, for mapping actions by a relabelling.
    checker_keys: rustc_hash::FxHashMap<String, usize>,
    keep: DistributedGroups,
}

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
        let atom_colour = points
            .atoms
            .iter()
            .map(|(predicate, args)| {
                args.iter()
                    .fold(mix(3, *predicate as u64), |h, &x| mix(h, colour[x]))
            })
            .collect();
        let agent_colour = points.of_agent.iter().map(|&p| colour[p]).collect();
        let mut swaps = Vec::new();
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
            for i in 0..block.len() {
                for j in i + 1..block.len() {
                    pairs.push(pair_swap(&stars, i, j));
                }
            }
            swaps.push(pairs);
        }
        let checker_keys = checker.into_keys();
        Some(Self {
            points,
            group,
            colour,
            atom_colour,
            agent_colour,
            swaps,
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

    /// The renaming that maps `model` to its representative, or `None` if `model` is its
    /// own representative.
    pub(crate) fn representative(&self, model: &KripkeModel) -> Option<Relabelling> {
        let signature = self.signatures(model);
        let mut image: Vec<u32> = (0..self.points.len as u32).collect();
        for block in &self.group.blocks {
            let mut order: Vec<usize> = (0..block.len()).collect();
            order.sort_by_key(|&u| (unit_signature(&block[u], &signature), u));
            // The unit of rank k goes to slot k.
            for (slot, &u) in order.iter().enumerate() {
                for (&from, &to) in block[u].iter().zip(&block[slot]) {
                    image[from] = to as u32;
                }
            }
        }
        let identity = image.iter().enumerate().all(|(i, &x)| x as usize == i);
        (!identity).then(|| Relabelling(image.into()))
    }

    /// `model` renamed by `relabelling`.
    pub(crate) fn apply(&self, model: &KripkeModel, relabelling: &Relabelling) -> KripkeModel {
        let renaming = self.renaming(relabelling);
        model
            .renamed(&renaming.atoms, &renaming.agents)
            .expect("a relabelling renames within the vocabulary")
    }

    fn renaming(&self, relabelling: &Relabelling) -> Renaming {
        let image: Vec<usize> = (0..self.points.len).map(|p| relabelling.image(p)).collect();
        self.points
            .renaming(&image)
            .expect("a relabelling is a product of verified swaps")
    }

    /// The actions a search may skip at `model` (a stored representative): every action
    /// that is the image of an earlier one under a swap of two units that fixes `model`
    /// (their successors are images of one another, so equal after contraction and
    /// relabelling). The swaps tried are those of units with equal signatures, adjacent in
    /// signature order; each is checked exactly (equal canonical forms).
    pub(crate) fn symmetric_actions(&self, model: &KripkeModel, num_actions: usize) -> Vec<bool> {
        let signature = self.signatures(model);
        let mut orbit = UnionFind::new(num_actions);
        let mut any = false;
        let mut canonical = None;
        for (b, block) in self.group.blocks.iter().enumerate() {
            let mut order: Vec<(u64, usize)> = (0..block.len())
                .map(|u| (unit_signature(&block[u], &signature), u))
                .collect();
            order.sort_unstable();
            for pair in order.windows(2) {
                let ((s, u), (t, v)) = (pair[0], pair[1]);
                if s != t {
                    continue;
                }
                let (i, j) = (u.min(v), u.max(v));
                let image = swap(self.points.len, &block[i], &block[j]);
                let renaming = self
                    .points
                    .renaming(&image)
                    .expect("a swap within a block is verified");
                let fixed = fixed_by(model, &renaming).unwrap_or_else(|| {
                    let moved = model
                        .renamed(&renaming.atoms, &renaming.agents)
                        .expect("a swap renames within the vocabulary");
                    let here =
                        canonical.get_or_insert_with(|| model.canonical_preserving(&self.keep));
                    moved.canonical_preserving(&self.keep) == *here
                });
                if !fixed {
                    continue;
                }
                let actions = &self.swaps[b][pair_index(block.len(), i, j)];
                for (a, &image) in actions.iter().enumerate() {
                    orbit.union(a, image as usize);
                    any = true;
                }
            }
        }
        if !any {
            return vec![false; num_actions];
        }
        (0..num_actions).map(|a| orbit.find(a) != a).collect()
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

    /// Each point's signature at `model`.
    fn signatures(&self, model: &KripkeModel) -> Vec<u64> {
        let n = model.num_worlds();
        let mut colour: Vec<u64> = model
            .worlds()
            .map(|w| {
                let mut h = u64::from(model.is_designated(w)).wrapping_add(7);
                for p in model.true_atoms(w) {
                    h = h.wrapping_add(spread(self.atom_colour[p.index()]));
                }
                spread(h)
            })
            .collect();
        let agents: Vec<_> = model.vocab().agents().collect();
        let mut seen: Vec<u64> = vec![0; n];
        let mut agent_signature = vec![0u64; agents.len()];
        for round in 0..2 {
            let mut next: Vec<u64> = colour.clone();
            for &a in &agents {
                successor_sums(model, a, &colour, &mut seen);
                let ac = self.agent_colour[a.index()];
                let mut total = 0u64;
                for w in 0..n {
                    let edge = mix(ac, seen[w]);
                    next[w] = next[w].wrapping_add(spread(edge));
                    total = total.wrapping_add(spread(mix(colour[w], seen[w])));
                }
                if round == 1 {
                    agent_signature[a.index()] = total;
                }
            }
            if round == 0 {
                colour = next.into_iter().map(spread).collect();
            }
        }
        let mut atom_signature = vec![0u64; self.atom_colour.len()];
        for w in model.worlds() {
            for p in model.true_atoms(w) {
                atom_signature[p.index()] =
                    atom_signature[p.index()].wrapping_add(spread(colour[w.index()]));
            }
        }
        let mut signature: Vec<u64> = (0..self.points.len)
            .map(|p| match self.points.agent[p] {
                Some(a) => spread(mix(self.colour[p], agent_signature[a.index()])),
                None => spread(self.colour[p]),
            })
            .collect();
        for (p, (predicate, args)) in self.points.atoms.iter().enumerate() {
            for (position, &x) in args.iter().enumerate() {
                let h = mix(mix(*predicate as u64, position as u64), atom_signature[p]);
                signature[x] = signature[x].wrapping_add(spread(h));
            }
        }
        signature
    }
}

/// The sum, over the worlds agent `a` considers possible from each world, of their colours,
/// into `out` (per class once where the relation is stored by classes).
fn successor_sums(model: &KripkeModel, a: del_core::AgentId, colour: &[u64], out: &mut [u64]) {
    let relation = model.relation(a);
    if let Some(class_of) = relation.classes() {
        let classes = class_of.iter().map(|&c| c as usize + 1).max().unwrap_or(0);
        let mut sums = vec![0u64; classes];
        for (w, &c) in class_of.iter().enumerate() {
            sums[c as usize] = sums[c as usize].wrapping_add(spread(colour[w]));
        }
        for (w, &c) in class_of.iter().enumerate() {
            out[w] = sums[c as usize];
        }
        return;
    }
    for w in model.worlds() {
        out[w.index()] = relation
            .successors(w)
            .iter()
            .fold(0u64, |s, v| s.wrapping_add(spread(colour[v.index()])));
    }
}

/// Whether `renaming` maps `model` (a contracted state) to an isomorphic model, decided
/// directly when no two worlds have the same valuation (then an isomorphism can only map each
/// world to the world whose valuation is its renamed valuation): `None` when two worlds share
/// a valuation. Two contracted models are bisimilar exactly when they are isomorphic, so this
/// is the same test as comparing canonical forms.
///
/// # Complexity
///
/// O(|W| · |P| / 64 + Σ_a |R_a|), with relations stored by classes compared class by class.
fn fixed_by(model: &KripkeModel, renaming: &Renaming) -> Option<bool> {
    let valuations = model.valuations();
    let stride = valuations.stride();
    let mut world_of: rustc_hash::FxHashMap<&[u64], usize> = rustc_hash::FxHashMap::default();
    world_of.reserve(model.num_worlds());
    for w in model.worlds() {
        if world_of.insert(valuations.world(w), w.index()).is_some() {
            return None;
        }
    }
    let mut image = vec![0usize; model.num_worlds()];
    let mut bits = vec![0u64; stride];
    for w in model.worlds() {
        bits.fill(0);
        for p in model.true_atoms(w) {
            let q = renaming.atoms[p.index()].index();
            bits[q / 64] |= 1 << (q % 64);
        }
        let Some(&v) = world_of.get(&bits[..]) else {
            return Some(false);
        };
        if model.is_designated(w) != model.is_designated(del_core::WorldId::new(v)) {
            return Some(false);
        }
        image[w.index()] = v;
    }
    for a in model.vocab().agents() {
        let from = model.relation(a);
        let to = model.relation(renaming.agents[a.index()]);
        let same = match (from.classes(), to.classes()) {
            (Some(mine), Some(theirs)) => same_classes(mine, theirs, &image),
            _ => model.worlds().all(|w| {
                let successors = from.successors(w);
                let target = del_core::WorldId::new(image[w.index()]);
                to.successors(target).len() == successors.len()
                    && successors
                        .iter()
                        .all(|v| to.has_edge(target, del_core::WorldId::new(image[v.index()])))
            }),
        };
        if !same {
            return Some(false);
        }
    }
    Some(true)
}

/// Whether the bijection `image` maps the partition `mine` onto `theirs` (classes of each
/// world, numbered densely).
fn same_classes(mine: &[u32], theirs: &[u32], image: &[usize]) -> bool {
    let classes = mine.len() + 1;
    let mut forward = vec![u32::MAX; classes];
    let mut backward = vec![u32::MAX; classes];
    for (w, &c) in mine.iter().enumerate() {
        let d = theirs[image[w]];
        let (c, d) = (c as usize, d as usize);
        if c >= classes || d >= classes {
            return false;
        }
        if forward[c] == u32::MAX && backward[d] == u32::MAX {
            forward[c] = d as u32;
            backward[d] = c as u32;
        } else if forward[c] != d as u32 || backward[d] != c as u32 {
            return false;
        }
    }
    true
}

/// A unit's signature: its points' signatures in order.
fn unit_signature(unit: &[usize], signature: &[u64]) -> u64 {
    unit.iter().fold(0, |h, &p| mix(h, signature[p]))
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

/// Combines two hash values (order matters).
fn mix(h: u64, x: u64) -> u64 {
    spread(h ^ x.wrapping_mul(0x9e37_79b9_7f4a_7c15)).wrapping_add(x)
}

/// A 64-bit finaliser (splitmix64's), so that sums of spread values make multiset hashes.
fn spread(mut x: u64) -> u64 {
    x ^= x >> 30;
    x = x.wrapping_mul(0xbf58_476d_1ce5_e9b5);
    x ^= x >> 27;
    x = x.wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}
