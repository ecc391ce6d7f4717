//! Product update of a model whose every relation is stored by its classes and observed
//! through one frame that is an equivalence (the S5 models and public, semi-private and
//! private actions of epistemic planning): the generated pairs found by union-find over
//! class keys, one sequential pass per agent, instead of a walk from the seeds that jumps
//! from class to class.
//!
//! In such a product, (w, e) and (v, f) are related for agent a exactly when w and v share
//! a's class and e and f share a's frame class: every relation of the product is the
//! equivalence of the key (class of w, class of e), and the pairs reachable from the seeds
//! are the union-find components of the seeds.

use crate::ids::{EventId, WorldId};
use crate::model::Relation;
use crate::sets::WorldSet;
use crate::union_find::UnionFind;

/// One agent's key of a pair: its class in the model and its event's class in the frame the
/// agent observes through.
pub(crate) struct ClassKeys<'m> {
    /// The class of each world (dense, `0..num_classes`).
    pub(crate) classes: &'m [u32],
    pub(crate) num_classes: usize,
    /// The class of each event (its frame class's least event).
    pub(crate) event_class: Vec<usize>,
}

impl ClassKeys<'_> {
    /// The agent's relation over the pairs `origin`: the equivalence of their keys, classes
    /// numbered by first appearance (the dense numbering `Relation::from_classes` would
    /// make).
    pub(crate) fn relation(&self, origin: &[(WorldId, EventId)], num_events: usize) -> Relation {
        let mut number = vec![u32::MAX; self.num_classes * num_events];
        let mut next = 0u32;
        let class_of: Vec<u32> = origin
            .iter()
            .map(|&pair| {
                let slot = &mut number[self.key(pair, num_events)];
                if *slot == u32::MAX {
                    *slot = next;
                    next += 1;
                }
                *slot
            })
            .collect();
        Relation::from_dense_classes(class_of, next as usize)
    }

    /// The key of a pair: `class of w · |E| + class of e`, dense below
    /// `num_classes · |E|`.
    pub(crate) fn key(&self, (w, e): (WorldId, EventId), num_events: usize) -> usize {
        self.classes[w.index()] as usize * num_events + self.event_class[e.index()]
    }
}

/// The pairs generated from `seeds` (pairs (w, e) with w ⊨ pre(e)), numbered seeds first in
/// their order and then the others in order of (world, event), and each agent's relation over
/// them, stored by classes.
///
/// # Complexity
///
/// O(|W|·|E| + A · P · α(P)) for P pairs with their preconditions and A agents, each agent
/// one pass over the pairs in world order.
pub(crate) fn class_product(
    num_worlds: usize,
    pre: &[WorldSet],
    keys: &[ClassKeys<'_>],
    seeds: &[(WorldId, EventId)],
) -> (Vec<(WorldId, EventId)>, Vec<Relation>) {
    let num_events = pre.len();
    // Every pair whose precondition holds, in order of (world, event).
    let mut id_of = vec![u32::MAX; num_worlds * num_events];
    let mut pairs: Vec<(WorldId, EventId)> = Vec::with_capacity(num_worlds);
    for w in 0..num_worlds {
        for (e, holds) in pre.iter().enumerate() {
            if holds.contains(WorldId::new(w)) {
                id_of[w * num_events + e] = pairs.len() as u32;
                pairs.push((WorldId::new(w), EventId::new(e)));
            }
        }
    }
    // Pairs of one key are joined agent by agent: the components are the pairs connected by
    // the union of the relations.
    let mut components = UnionFind::new(pairs.len());
    let mut first: Vec<u32> = Vec::new();
    for agent in keys {
        first.clear();
        first.resize(agent.num_classes * num_events, u32::MAX);
        for (p, &pair) in pairs.iter().enumerate() {
            let slot = &mut first[agent.key(pair, num_events)];
            if *slot == u32::MAX {
                *slot = p as u32;
            } else {
                components.union(*slot, p as u32);
            }
        }
    }
    let mut kept = vec![false; pairs.len()];
    let mut new_id = vec![u32::MAX; pairs.len()];
    let mut origin: Vec<(WorldId, EventId)> = Vec::with_capacity(pairs.len());
    for &(w, e) in seeds {
        let p = id_of[w.index() * num_events + e.index()];
        debug_assert!(p != u32::MAX, "a seed's precondition holds");
        kept[components.find(p) as usize] = true;
        if new_id[p as usize] == u32::MAX {
            new_id[p as usize] = origin.len() as u32;
            origin.push((w, e));
        }
    }
    for (p, &pair) in pairs.iter().enumerate() {
        if new_id[p] == u32::MAX && kept[components.find(p as u32) as usize] {
            new_id[p] = origin.len() as u32;
            origin.push(pair);
        }
    }
    let relations = keys
        .iter()
        .map(|agent| agent.relation(&origin, num_events))
        .collect();
    (origin, relations)
}
