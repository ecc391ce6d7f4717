//! Event models compiled for packed updates: every precondition, postcondition and
//! observability condition of the action in one [`Program`], so shared subformulas are
//! evaluated once per update.

use super::program::{NodeId, Program};
use crate::distributed::DistributedGroups;
use crate::event::{EventModel, Observability};
use crate::ids::{AtomId, EventId, FrameId};

/// An event model compiled for [`packed updates`](crate::PreparedModel::packed_update).
///
/// Compile each action once and reuse it for every state: compiling costs about what one
/// evaluation of the action's formulas does.
///
/// # Example
///
/// ```
/// use del_core::action_type::public_announcement;
/// use del_core::{Formula, ModelBuilder, PackedAction, PackedCache, PackedUpdate, UpdateConfig, Vocabulary};
/// use std::sync::Arc;
///
/// let mut v = Vocabulary::new();
/// let a = v.add_agent("a").unwrap();
/// let p = v.add_atom("p", &[]).unwrap();
/// let v = Arc::new(v);
/// let mut b = ModelBuilder::new(v.clone());
/// let (w0, w1) = (b.add_world([p]), b.add_world([]));
/// b.add_class(a, &[w0, w1]);
/// b.designate(w0);
/// let m = b.build().unwrap();
/// let announce = PackedAction::new(public_announcement("ann", v, Formula::atom(p)).unwrap());
/// let mut cache = PackedCache::new();
/// let done = m.prepare().packed_update(&announce, UpdateConfig::new(), false, &mut cache).unwrap();
/// assert_eq!(done, PackedUpdate::Packed);
/// assert_eq!(cache.whole().num_worlds(), 1);
/// ```
#[derive(Clone, Debug)]
pub struct PackedAction {
    action: EventModel,
    pub(super) program: Program,
    /// The nodes `0..designated_segment` are those of the designated events' preconditions.
    pub(super) designated_segment: usize,
    /// The precondition node of each event.
    pub(super) pre: Vec<NodeId>,
    /// `post_items[post_spans[e].0..post_spans[e].1]` are event e's postconditions.
    post_spans: Vec<(u32, u32)>,
    post_items: Vec<(AtomId, NodeId)>,
    /// How each agent observes.
    pub(super) observation: Vec<Observation>,
    /// The groups whose distributed knowledge the updates' contraction keeps.
    pub(super) keep: DistributedGroups,
}

/// How an agent observes the action, with its conditions compiled.
#[derive(Clone, Debug)]
pub(super) enum Observation {
    Fixed(FrameId),
    /// The frame of the first condition that holds.
    Conditional(Vec<(NodeId, FrameId)>),
}

impl PackedAction {
    /// Compiles `action`; its updates are contracted by plain bisimulation, like
    /// [`KripkeModel::canonical`](crate::KripkeModel::canonical).
    #[must_use]
    pub fn new(action: EventModel) -> Self {
        Self::keeping(action, DistributedGroups::new())
    }

    /// Compiles `action` so that its updates are contracted keeping the distributed
    /// knowledge of `keep`, like
    /// [`KripkeModel::canonical_preserving`](crate::KripkeModel::canonical_preserving): the
    /// same words, except where a class had to be split into single worlds, whose numbering
    /// follows the order in which the product meets them.
    #[must_use]
    pub fn keeping(action: EventModel, keep: DistributedGroups) -> Self {
        let mut program = Program::default();
        // The designated events' preconditions first, as the first segment.
        let mut pre = vec![0; action.num_events()];
        for e in action.designated().iter() {
            pre[e.index()] = program.add(action.event(e).precondition());
        }
        let designated_segment = program.len();
        for e in action.event_ids() {
            if !action.designated().contains(e) {
                pre[e.index()] = program.add(action.event(e).precondition());
            }
        }
        let mut post_spans = Vec::with_capacity(action.num_events());
        let mut post_items = Vec::new();
        for e in action.event_ids() {
            let start = post_items.len() as u32;
            for (atom, phi) in action.event(e).postconditions() {
                post_items.push((*atom, program.add(phi)));
            }
            post_spans.push((start, post_items.len() as u32));
        }
        let observation = action
            .vocab()
            .agents()
            .map(|a| match action.observability(a) {
                Observability::Fixed(q) => Observation::Fixed(*q),
                Observability::Conditional(list) => Observation::Conditional(
                    list.iter()
                        .map(|(cond, q)| (program.add(cond), *q))
                        .collect(),
                ),
            })
            .collect();
        Self {
            action,
            program,
            designated_segment,
            pre,
            post_spans,
            post_items,
            observation,
            keep,
        }
    }

    /// The event model.
    #[must_use]
    pub fn action(&self) -> &EventModel {
        &self.action
    }

    /// The postconditions of `e`, compiled.
    pub(super) fn posts(&self, e: EventId) -> &[(AtomId, NodeId)] {
        let (start, end) = self.post_spans[e.index()];
        &self.post_items[start as usize..end as usize]
    }
}
