//! The signatures that order a state's units: colour refinement of the state's worlds, read
//! straight from a packed state's words or from a model, with reusable buffers.
//!
//! Every colour is built from the state and from colours that a symmetry of the task does
//! not change (a point's block and position in its unit, an atom's predicate and its
//! arguments' colours), so the signature of point p at state s is the signature of g(p) at
//! g·s for every symmetry g: equal signatures are necessary for two units to be swapped by
//! a symmetry that fixes s, never sufficient (the swap is checked exactly before it is used).

use del_core::{AgentId, KripkeModel, PackedRef, WorldId};

/// A state as the signatures read it: a packed state's words or a model.
#[derive(Copy, Clone)]
pub(crate) enum View<'a> {
    /// A packed canonical state.
    Packed(PackedRef<'a>),
    /// A model (a canonical state too large to pack, or one about to be interned).
    Model(&'a KripkeModel),
}

impl View<'_> {
    pub(super) fn num_worlds(self) -> usize {
        match self {
            View::Packed(packed) => packed.num_worlds(),
            View::Model(model) => model.num_worlds(),
        }
    }

    fn is_designated(self, w: usize) -> bool {
        match self {
            View::Packed(packed) => packed.designated_word() >> w & 1 == 1,
            View::Model(model) => model.is_designated(WorldId::new(w)),
        }
    }

    /// Calls `f` with each atom true at world `w` (read off its valuation's words).
    fn for_true_atoms(self, w: usize, mut f: impl FnMut(usize)) {
        let valuation = match self {
            View::Packed(packed) => packed.valuation(w),
            View::Model(model) => model.valuations().world(WorldId::new(w)),
        };
        for (k, &word) in valuation.iter().enumerate() {
            let mut word = word;
            while word != 0 {
                f(k * 64 + word.trailing_zeros() as usize);
                word &= word - 1;
            }
        }
    }

    /// The sum, over the worlds agent `a` considers possible from each world, of their
    /// colours, into `out` (per class once where a model's relation is stored by classes).
    fn successor_sums(self, a: AgentId, colour: &[u64], sums: &mut Vec<u64>, out: &mut [u64]) {
        match self {
            View::Packed(packed) => {
                for (slot, &row) in out.iter_mut().zip(packed.successor_row(a)) {
                    let mut word = row;
                    let mut total = 0u64;
                    while word != 0 {
                        total = total.wrapping_add(colour[word.trailing_zeros() as usize]);
                        word &= word - 1;
                    }
                    *slot = total;
                }
            }
            View::Model(model) => {
                let relation = model.relation(a);
                if let Some(class_of) = relation.classes() {
                    let classes = class_of.iter().map(|&c| c as usize + 1).max().unwrap_or(0);
                    sums.clear();
                    sums.resize(classes, 0);
                    for (w, &c) in class_of.iter().enumerate() {
                        sums[c as usize] = sums[c as usize].wrapping_add(colour[w]);
                    }
                    for (slot, &c) in out.iter_mut().zip(class_of) {
                        *slot = sums[c as usize];
                    }
                    return;
                }
                for (w, slot) in out.iter_mut().enumerate() {
                    *slot = relation
                        .successors(WorldId::new(w))
                        .iter()
                        .fold(0u64, |s, v| s.wrapping_add(colour[v.index()]));
                }
            }
        }
    }
}

/// What the signatures of a task's points are made from: the colours a symmetry does not
/// change.
#[derive(Debug)]
pub(super) struct Colours {
    /// Each point's colour: its block and position in its unit, or its own number for a
    /// point no symmetry moves.
    point: Vec<u64>,
    /// Each atom's colour (its predicate and its arguments' colours), spread.
    atom: Vec<u64>,
    /// Each agent's colour.
    agent: Vec<u64>,
    /// Each point's agent, if it is one.
    agent_of: Vec<Option<AgentId>>,
    /// For each atom, the points it names, each with the colour of its predicate and
    /// position there.
    naming: Vec<Vec<(usize, u64)>>,
    /// What the atoms contribute to each point's signature at a state where none holds.
    none_true: Vec<u64>,
}

impl Colours {
    /// The colours of points, atoms and agents, with `atom_args` each atom's predicate and
    /// argument points.
    pub(super) fn new(
        point: Vec<u64>,
        atom: Vec<u64>,
        agent: Vec<u64>,
        agent_of: Vec<Option<AgentId>>,
        atom_args: &[(usize, Vec<usize>)],
    ) -> Self {
        let naming: Vec<Vec<(usize, u64)>> = atom_args
            .iter()
            .map(|(predicate, args)| {
                args.iter()
                    .enumerate()
                    .map(|(position, &x)| (x, mix(*predicate as u64, position as u64)))
                    .collect()
            })
            .collect();
        let mut none_true = vec![0u64; point.len()];
        for names in &naming {
            for &(x, c) in names {
                none_true[x] = none_true[x].wrapping_add(spread(mix(c, 0)));
            }
        }
        Self {
            point,
            atom,
            agent,
            agent_of,
            naming,
            none_true,
        }
    }
}

/// The buffers of [`Colours::signatures`], reused from state to state.
#[derive(Debug, Default)]
pub(crate) struct SignatureScratch {
    colour: Vec<u64>,
    next: Vec<u64>,
    seen: Vec<u64>,
    sums: Vec<u64>,
    agent: Vec<u64>,
    atom: Vec<u64>,
    /// The atoms true at some world (bits).
    somewhere: Vec<u64>,
    /// The signatures of the last state, one per point.
    pub(super) point: Vec<u64>,
}

impl Colours {
    /// Each point's signature at `state`, into `scratch.point`: worlds coloured by their
    /// designation and true atoms, refined once by the colours each agent considers
    /// possible; an agent's signature sums its edges' colours, an atom's the colours of the
    /// worlds where it holds, a point's the signatures of its agent and of the atoms naming
    /// it (by predicate and position).
    ///
    /// # Complexity
    ///
    /// O(|P| + Σ_w |true atoms of w| + |A| · (|W| + Σ_a |R_a|)), no allocation once the
    /// buffers have grown (a relation stored by classes costs O(|W|)).
    pub(super) fn signatures(&self, state: View<'_>, scratch: &mut SignatureScratch) {
        let n = state.num_worlds();
        let SignatureScratch {
            colour,
            next,
            seen,
            sums,
            agent,
            atom,
            somewhere,
            point,
        } = scratch;
        somewhere.clear();
        somewhere.resize(self.atom.len().div_ceil(64), 0);
        colour.clear();
        colour.extend((0..n).map(|w| {
            let mut h = u64::from(state.is_designated(w)).wrapping_add(7);
            state.for_true_atoms(w, |p| {
                h = h.wrapping_add(self.atom[p]);
                somewhere[p / 64] |= 1 << (p % 64);
            });
            spread(h)
        }));
        seen.clear();
        seen.resize(n, 0);
        // Round one: each world's colour with, per agent, the multiset of colours it reaches.
        next.clear();
        next.extend_from_slice(colour);
        for (a, &agent_colour) in self.agent.iter().enumerate() {
            state.successor_sums(AgentId::new(a), colour, sums, seen);
            for (slot, &reached) in next.iter_mut().zip(seen.iter()) {
                *slot = slot.wrapping_add(mix(agent_colour, reached));
            }
        }
        for (c, &x) in colour.iter_mut().zip(next.iter()) {
            *c = spread(x);
        }
        // Round two, for the agents only: the multiset of (world colour, colours reached).
        agent.clear();
        for a in 0..self.agent.len() {
            state.successor_sums(AgentId::new(a), colour, sums, seen);
            let total = colour
                .iter()
                .zip(seen.iter())
                .fold(0u64, |t, (&c, &reached)| t.wrapping_add(mix(c, reached)));
            agent.push(total);
        }
        atom.clear();
        atom.resize(self.atom.len(), 0);
        for (w, &c) in colour.iter().enumerate() {
            state.for_true_atoms(w, |p| atom[p] = atom[p].wrapping_add(c));
        }
        point.clear();
        point.extend(
            self.point
                .iter()
                .zip(&self.agent_of)
                .zip(&self.none_true)
                .map(|((&colour, agent_of), &none)| {
                    let own = match agent_of {
                        Some(a) => spread(mix(colour, agent[a.index()])),
                        None => spread(colour),
                    };
                    own.wrapping_add(none)
                }),
        );
        // Only the atoms true somewhere change a point's signature from `none_true`.
        for (k, &word) in somewhere.iter().enumerate() {
            let mut word = word;
            while word != 0 {
                let p = k * 64 + word.trailing_zeros() as usize;
                word &= word - 1;
                for &(x, c) in &self.naming[p] {
                    let change = spread(mix(c, atom[p])).wrapping_sub(spread(mix(c, 0)));
                    point[x] = point[x].wrapping_add(change);
                }
            }
        }
    }
}

/// A unit's signature: its points' signatures in order.
pub(super) fn unit_signature(unit: &[usize], signature: &[u64]) -> u64 {
    unit.iter().fold(0, |h, &p| mix(h, signature[p]))
}

/// Combines two hash values (order matters).
pub(super) fn mix(h: u64, x: u64) -> u64 {
    spread(h ^ x.wrapping_mul(0x9e37_79b9_7f4a_7c15)).wrapping_add(x)
}

/// A 64-bit finaliser (splitmix64's), so that sums of spread values make multiset hashes.
pub(super) fn spread(mut x: u64) -> u64 {
    x ^= x >> 30;
    x = x.wrapping_mul(0xbf58_476d_1ce5_e9b5);
    x ^= x >> 27;
    x = x.wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}
