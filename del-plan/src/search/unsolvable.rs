//! AO*'s memo of states proved unsolvable, kept across its iterations.
//!
//! AO* gives a state an infinite value when its Bellman value passes the number of states
//! met, which may be a cycle that later states break: such a value is revised again after
//! every iteration. A state is *proved* unsolvable, for good, when it is expanded, is not a
//! goal, and each of its actions has an outcome proved unsolvable (vacuously when no action
//! is applicable): a policy from it would have to continue at such an outcome. This is the
//! least fixed point of that rule, grown as states are expanded; proved states keep an
//! infinite value, are never revised again, and cut the size phase short.

use super::aostar::AndNode;

/// The states proved unsolvable so far.
#[derive(Debug, Default)]
pub(super) struct UnsolvableMemo {
    proved: Vec<bool>,
    /// Proved since [`take_new`](Self::take_new) was last called.
    new: Vec<usize>,
    on: bool,
}

impl UnsolvableMemo {
    /// An empty memo; with `on` false it never proves anything.
    pub(super) fn new(on: bool) -> Self {
        Self {
            on,
            ..Self::default()
        }
    }

    /// Whether `state` is proved unsolvable.
    pub(super) fn is_proved(&self, state: usize) -> bool {
        self.proved.get(state).copied().unwrap_or(false)
    }

    /// Records that `state` was expanded with the AND nodes `ands_of(state)`, and proves it
    /// and then, through `parents`, every expanded ancestor the rule now proves. A state
    /// the rule does not prove costs one pass over its AND nodes and no allocation.
    pub(super) fn expanded<'g>(
        &mut self,
        state: usize,
        is_goal: impl Fn(usize) -> bool,
        parents: &[Vec<usize>],
        ands_of: impl Fn(usize) -> Option<&'g [AndNode]>,
    ) {
        if !self.on {
            return;
        }
        let provable = |memo: &Self, s: usize| {
            !memo.is_proved(s)
                && !is_goal(s)
                && ands_of(s).is_some_and(|ands| {
                    ands.iter()
                        .all(|and| and.outcomes.iter().any(|&(_, o)| memo.is_proved(o)))
                })
        };
        if !provable(self, state) {
            return;
        }
        let mut queue = vec![state];
        while let Some(s) = queue.pop() {
            if !provable(self, s) {
                continue;
            }
            if self.proved.len() <= s {
                self.proved.resize(s + 1, false);
            }
            self.proved[s] = true;
            self.new.push(s);
            queue.extend(parents[s].iter().copied().filter(|&p| !self.is_proved(p)));
        }
    }

    /// The states proved since the last call.
    pub(super) fn take_new(&mut self) -> Vec<usize> {
        std::mem::take(&mut self.new)
    }
}
