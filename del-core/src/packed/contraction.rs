//! Bisimulation contraction and canonical ordering of a product of at most 64 worlds, on
//! words: the same partition, numbering and quotient as the general path.

use super::{bits, header, NO_PAIR, PACKED_MAX_WORLDS};
use crate::distributed::DistributedGroups;
use std::cmp::Ordering;

/// Scratch space of the contraction.
#[derive(Default, Debug)]
pub(super) struct Contraction {
    order: Vec<u8>,
    class: Vec<u32>,
    next_class: Vec<u32>,
    /// The classes each agent (then each kept group, jointly) reaches from each world
    /// (`a * 64 + p`).
    signature: Vec<u64>,
}

/// A product's worlds, as the contraction reads them.
pub(super) struct Product<'a> {
    pub(super) stride: usize,
    pub(super) num_agents: usize,
    pub(super) valuations: &'a [u64],
    /// `successors[a * 64 + p]`.
    pub(super) successors: &'a [u64],
    /// The groups whose distributed knowledge the contraction keeps.
    pub(super) groups: &'a DistributedGroups,
}

impl Product<'_> {
    fn valuation(&self, p: usize) -> &[u64] {
        &self.valuations[p * self.stride..(p + 1) * self.stride]
    }

    fn successors(&self, a: usize, p: usize) -> u64 {
        self.successors[a * PACKED_MAX_WORLDS + p]
    }

    /// The worlds every member of `group` considers possible together at `p`.
    fn joint_successors(&self, group: &[crate::ids::AgentId], p: usize) -> u64 {
        group
            .iter()
            .fold(!0, |acc, a| acc & self.successors(a.index(), p))
    }

    /// The worlds reachable from `from` (itself included) through any agent's edges.
    pub(super) fn reachable(&self, from: u64) -> u64 {
        let mut reached = from;
        let mut frontier = from;
        while frontier != 0 {
            let mut next = 0;
            for p in bits(frontier) {
                for a in 0..self.num_agents {
                    next |= self.successors(a, p);
                }
            }
            frontier = next & !reached;
            reached |= next;
        }
        reached
    }

    /// Refines `class` on the worlds of `order` until a round splits nothing (see
    /// [`crate::maximal_bisimulation`]); returns the number of classes.
    fn refine(
        &self,
        order: &mut [u8],
        class: &mut Vec<u32>,
        next_class: &mut Vec<u32>,
        signature: &mut [u64],
        mut num_classes: usize,
    ) -> usize {
        let relations = self.num_agents + self.groups.iter().len();
        loop {
            for &p in order.iter() {
                let p = p as usize;
                for a in 0..self.num_agents {
                    signature[a * PACKED_MAX_WORLDS + p] = class_word(class, self.successors(a, p));
                }
                for (g, group) in self.groups.iter().enumerate() {
                    signature[(self.num_agents + g) * PACKED_MAX_WORLDS + p] =
                        class_word(class, self.joint_successors(group, p));
                }
            }
            let compare = |x: usize, y: usize| {
                class[x].cmp(&class[y]).then_with(|| {
                    (0..relations)
                        .map(|r| {
                            compare_class_lists(
                                signature[r * PACKED_MAX_WORLDS + x],
                                signature[r * PACKED_MAX_WORLDS + y],
                            )
                        })
                        .find(|o| o.is_ne())
                        .unwrap_or(Ordering::Equal)
                })
            };
            order.sort_unstable_by(|&x, &y| compare(x as usize, y as usize));
            let count = number_runs(order, next_class, |x, y| compare(x, y).is_eq());
            std::mem::swap(class, next_class);
            if count == num_classes {
                return count;
            }
            num_classes = count;
        }
    }

    /// The classes (as bits) that some world of `keep` reaches through every member of a
    /// kept group but not through the group's joint relation.
    fn inexact_classes(&self, keep: u64, class: &[u32]) -> u64 {
        let mut inexact = 0;
        for group in self.groups.iter() {
            for p in bits(keep) {
                let reached = group.iter().fold(!0, |acc, a| {
                    acc & class_word(class, self.successors(a.index(), p))
                });
                inexact |= reached & !class_word(class, self.joint_successors(group, p));
            }
        }
        inexact
    }

    /// Appends to `out` the canonical form of the submodel on `keep` (closed under
    /// successors) with designated worlds `designated`: exactly what
    /// [`crate::KripkeModel::canonical_preserving`] computes for the product's groups (with none,
    /// [`crate::KripkeModel::canonical`]), written as packed words; where a class had to be split
    /// into single worlds, they are numbered in product order.
    ///
    /// The refinement is [`crate::maximal_bisimulation`]'s, step for step: classes start by
    /// sorted valuation, and each round sorts the worlds by signature (class, then per agent,
    /// then per kept group jointly, the sorted list of classes reached, compared by length
    /// first) and numbers the runs.
    /// With classes as bits of a word, two sorted lists of equal length compare as their
    /// least differing class: the list that has it is the smaller.
    pub(super) fn canonical_into(
        &self,
        keep: u64,
        designated: u64,
        scratch: &mut Contraction,
        out: &mut Vec<u64>,
    ) {
        let Contraction {
            order,
            class,
            next_class,
            signature,
        } = scratch;
        order.clear();
        order.extend(bits(keep).map(|p| p as u8));
        // Every entry read below is written first (for the worlds of `keep`), so the buffers
        // only grow and are never cleared: zeroing them cost more than the refinement.
        grow(class, PACKED_MAX_WORLDS);
        grow(next_class, PACKED_MAX_WORLDS);
        grow(
            signature,
            (self.num_agents + self.groups.iter().len()) * PACKED_MAX_WORLDS,
        );

        order.sort_unstable_by(|&a, &b| self.valuation(a as usize).cmp(self.valuation(b as usize)));
        let mut num_classes =
            number_runs(order, class, |a, b| self.valuation(a) == self.valuation(b));
        if num_classes < order.len() {
            // Refinement, then (with groups to keep) the exactness check and the split of
            // inexact classes into single worlds, as `preserving_bisimulation` does.
            loop {
                num_classes = self.refine(order, class, next_class, signature, num_classes);
                let inexact = self.inexact_classes(keep, class);
                if inexact == 0 {
                    break;
                }
                order.sort_unstable_by_key(|&p| (class[p as usize], p));
                next_class[..PACKED_MAX_WORLDS].copy_from_slice(&class[..PACKED_MAX_WORLDS]);
                let old = &*next_class;
                num_classes = number_runs(order, class, |x, y| {
                    old[x] == old[y] && inexact >> old[x] & 1 == 0
                });
            }
        }
        // The quotient: each class through its least world (bisimilar worlds share their
        // valuation and, the partition being stable, the classes they reach).
        let mut representative = [NO_PAIR; PACKED_MAX_WORLDS];
        for p in bits(keep) {
            let slot = &mut representative[class[p] as usize];
            if *slot == NO_PAIR {
                *slot = p as u8;
            }
        }
        let representatives = &representative[..num_classes];
        out.push(header(num_classes, self.stride, self.num_agents));
        out.push(class_word(class, designated));
        for &p in representatives {
            out.extend_from_slice(self.valuation(p as usize));
        }
        for a in 0..self.num_agents {
            for &p in representatives {
                out.push(class_word(class, self.successors(a, p as usize)));
            }
        }
    }
}

/// The classes of the worlds of `word`, as bits.
fn class_word(class: &[u32], word: u64) -> u64 {
    bits(word).fold(0u64, |acc, v| acc | 1 << class[v])
}

/// Makes `buffer` at least `len` long.
fn grow<T: Default + Clone>(buffer: &mut Vec<T>, len: usize) {
    if buffer.len() < len {
        buffer.resize(len, T::default());
    }
}

/// How two sorted lists of classes, given as words, compare: by length, then at the least
/// class in which they differ (the list holding it is the smaller).
fn compare_class_lists(x: u64, y: u64) -> Ordering {
    if x == y {
        return Ordering::Equal;
    }
    x.count_ones().cmp(&y.count_ones()).then_with(|| {
        let least = (x ^ y).trailing_zeros();
        if x >> least & 1 == 1 {
            Ordering::Less
        } else {
            Ordering::Greater
        }
    })
}

/// Numbers the runs of equal neighbours in `order` 0, 1, … into `class`; returns the number
/// of runs.
fn number_runs(order: &[u8], class: &mut [u32], same: impl Fn(usize, usize) -> bool) -> usize {
    let mut current = 0u32;
    for (i, &p) in order.iter().enumerate() {
        if i > 0 && !same(order[i - 1] as usize, p as usize) {
            current += 1;
        }
        class[p as usize] = current;
    }
    if order.is_empty() {
        0
    } else {
        current as usize + 1
    }
}
