//! The groups whose distributed knowledge a contraction must keep: D_G is not invariant
//! under bisimulation, so contraction has to be told which joint relations matter.
//!
//! Two worlds can be bisimilar while the intersection of two agents' relations is empty at
//! one and not at the other: at w1 agent a considers only w0 possible and agent b only w1,
//! at w0 both consider only w0; with equal valuations the two worlds are bisimilar, yet
//! D_{a,b} ⊥ holds at w1 and fails at w0. [`crate::KripkeModel::contract_preserving`]
//! contracts by a finer partition that keeps every D_G of the groups listed here.

use crate::event::{EventModel, Observability};
use crate::formula::Formula;
use crate::ids::AgentId;
use smallvec::SmallVec;

/// A set of groups of two or more agents whose distributed knowledge must survive
/// contraction (groups of one agent are plain knowledge, which bisimulation keeps).
///
/// # Example
///
/// ```
/// use del_core::{AgentId, DistributedGroups, Formula, Group};
///
/// let (a, b) = (AgentId::new(0), AgentId::new(1));
/// let f = Formula::distributed(Group::Agents([b, a, b].into_iter().collect()), Formula::False);
/// let groups = DistributedGroups::of_formula(&f, 2);
/// assert_eq!(groups.iter().collect::<Vec<_>>(), vec![&[a, b][..]]);
/// // Knowledge of one agent needs nothing beyond bisimulation.
/// let k = Formula::distributed(Group::Agents([a].into_iter().collect()), Formula::False);
/// assert!(DistributedGroups::of_formula(&k, 2).is_empty());
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct DistributedGroups {
    /// Each group's members sorted and distinct; the groups sorted and distinct.
    groups: Vec<SmallVec<[AgentId; 4]>>,
}

impl DistributedGroups {
    /// No group: contraction by plain bisimulation.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The groups of the distributed-knowledge modalities in `formula`, including those in
    /// the preconditions, postconditions and observability conditions of the actions of its
    /// dynamic modalities (they are evaluated in the model the formula is evaluated in).
    #[must_use]
    pub fn of_formula(formula: &Formula, num_agents: usize) -> Self {
        let mut groups = Self::new();
        groups.add_formula(formula, num_agents);
        groups
    }

    /// Adds the groups of `formula` (see [`DistributedGroups::of_formula`]).
    pub fn add_formula(&mut self, formula: &Formula, num_agents: usize) {
        for sub in formula.subformulas() {
            match sub {
                Formula::Distributed(g, _) => self.add_group(&g.members(num_agents)),
                Formula::After { action, .. } => self.add_action(action),
                _ => {}
            }
        }
    }

    /// Adds the groups of every formula of `action`: preconditions, postconditions and
    /// observability conditions.
    pub fn add_action(&mut self, action: &EventModel) {
        let num_agents = action.vocab().num_agents();
        for e in action.event_ids() {
            let event = action.event(e);
            self.add_formula(event.precondition(), num_agents);
            for (_, post) in event.postconditions() {
                self.add_formula(post, num_agents);
            }
        }
        for a in action.vocab().agents() {
            if let Observability::Conditional(cases) = action.observability(a) {
                for (condition, _) in cases {
                    self.add_formula(condition, num_agents);
                }
            }
        }
    }

    /// Adds one group; a group of fewer than two distinct agents adds nothing.
    pub fn add_group(&mut self, members: &[AgentId]) {
        let mut group: SmallVec<[AgentId; 4]> = members.iter().copied().collect();
        group.sort_unstable();
        group.dedup();
        if group.len() < 2 {
            return;
        }
        if let Err(at) = self.groups.binary_search(&group) {
            self.groups.insert(at, group);
        }
    }

    /// Whether there is no group (plain bisimulation keeps everything).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.groups.is_empty()
    }

    /// The groups, each as its sorted members, in sorted order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &[AgentId]> + '_ {
        self.groups.iter().map(|g| &g[..])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formula::Group;

    fn group(agents: &[usize]) -> Group {
        Group::Agents(agents.iter().map(|&a| AgentId::new(a)).collect())
    }

    #[test]
    fn groups_are_collected_once_each_and_sorted() {
        let f = Formula::and(vec![
            Formula::distributed(group(&[2, 0]), Formula::True),
            Formula::not(Formula::distributed(group(&[0, 2]), Formula::False)),
            Formula::knows(
                AgentId::new(1),
                Formula::distributed(Group::All, Formula::True),
            ),
        ]);
        let groups = DistributedGroups::of_formula(&f, 3);
        let listed: Vec<Vec<usize>> = groups
            .iter()
            .map(|g| g.iter().map(|a| a.index()).collect())
            .collect();
        assert_eq!(listed, vec![vec![0, 1, 2], vec![0, 2]]);
    }

    #[test]
    fn the_all_group_of_one_agent_is_plain_knowledge() {
        let f = Formula::distributed(Group::All, Formula::True);
        assert!(DistributedGroups::of_formula(&f, 1).is_empty());
        assert!(!DistributedGroups::of_formula(&f, 2).is_empty());
    }
}
