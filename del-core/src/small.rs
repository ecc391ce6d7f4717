//! Model checking for models of at most 64 worlds, with every world set in one machine word.
//!
//! Most epistemic states a planner meets are that small, and there the general evaluator's
//! cost is not the logic but building a set per subformula. This path keeps each atom's
//! extension and each agent's successor sets as words, computed once per model, and
//! evaluates a formula with word operations and no allocation. It is an optimisation only:
//! the property tests check it against the naive reference evaluator.

use crate::formula::Formula;
use crate::ids::WorldId;
use crate::model::KripkeModel;

/// The largest model the word evaluator handles.
pub(crate) const MAX_WORLDS: usize = 64;

/// Per-model words: each atom's extension, and each agent's successor set at each world.
#[derive(Clone, Debug)]
pub(crate) struct WordIndex {
    atoms: Vec<u64>,
    /// `successors[a * n + w]`.
    successors: Vec<u64>,
    num_worlds: usize,
}

impl WordIndex {
    pub(crate) fn new(model: &KripkeModel) -> Self {
        let n = model.num_worlds();
        debug_assert!(n <= MAX_WORLDS);
        // Transposing the valuations a set bit at a time costs what the true atoms number,
        // not atoms × worlds.
        let mut atoms = vec![0u64; model.vocab.num_atoms()];
        for w in 0..n {
            for (k, &word) in model.valuations.world(WorldId::new(w)).iter().enumerate() {
                let mut bits = word;
                while bits != 0 {
                    let b = bits.trailing_zeros() as usize;
                    atoms[k * 64 + b] |= 1 << w;
                    bits &= bits - 1;
                }
            }
        }
        let mut successors = Vec::with_capacity(model.vocab.num_agents() * n);
        for a in model.vocab.agents() {
            for w in model.worlds() {
                successors.push(
                    model
                        .successors(a, w)
                        .iter()
                        .fold(0u64, |acc, v| acc | 1 << v.index()),
                );
            }
        }
        Self {
            atoms,
            successors,
            num_worlds: n,
        }
    }

    fn full(&self) -> u64 {
        if self.num_worlds == 64 {
            u64::MAX
        } else {
            (1u64 << self.num_worlds) - 1
        }
    }

    fn succ(&self, agent: usize, w: usize) -> u64 {
        self.successors[agent * self.num_worlds + w]
    }

    /// The worlds w where `accessible(w) ⊆ inside`, `accessible` given per world.
    fn boxed(&self, inside: u64, accessible: impl Fn(usize) -> u64) -> u64 {
        (0..self.num_worlds).fold(0u64, |acc, w| {
            acc | u64::from(accessible(w) & !inside == 0) << w
        })
    }

    /// The extension of an operand of a Boolean connective: atoms, most of the operands of
    /// grounded conditional effects, are read here without a call.
    #[inline(always)]
    fn operand(&self, model: &KripkeModel, formula: &Formula) -> u64 {
        match formula {
            Formula::Atom(p) => self.atoms[p.index()],
            Formula::Not(inner) => match &**inner {
                Formula::Atom(p) => !self.atoms[p.index()] & self.full(),
                _ => self.eval(model, formula),
            },
            _ => self.eval(model, formula),
        }
    }

    /// The extension of `formula` at `model`, whose index this is.
    pub(crate) fn eval(&self, model: &KripkeModel, formula: &Formula) -> u64 {
        let full = self.full();
        match formula {
            Formula::True => full,
            Formula::False => 0,
            Formula::Atom(p) => self.atoms[p.index()],
            Formula::Not(f) => !self.operand(model, f) & full,
            Formula::And(fs) => {
                let mut acc = full;
                for f in fs {
                    if acc == 0 {
                        break;
                    }
                    acc &= self.operand(model, f);
                }
                acc
            }
            Formula::Or(fs) => {
                let mut acc = 0;
                for f in fs {
                    if acc == full {
                        break;
                    }
                    acc |= self.operand(model, f);
                }
                acc
            }
            Formula::Implies(a, b) => (!self.eval(model, a) | self.eval(model, b)) & full,
            Formula::Iff(a, b) => !(self.eval(model, a) ^ self.eval(model, b)) & full,
            Formula::OneOf(fs) => {
                let (mut once, mut twice) = (0u64, 0u64);
                for f in fs {
                    let s = self.eval(model, f);
                    twice |= once & s;
                    once |= s;
                }
                once & !twice
            }
            Formula::Knows(a, f) => {
                let s = self.eval(model, f);
                self.boxed(s, |w| self.succ(a.index(), w))
            }
            Formula::KnowsWhether(a, f) => {
                let s = self.eval(model, f);
                self.boxed(s, |w| self.succ(a.index(), w))
                    | self.boxed(!s & full, |w| self.succ(a.index(), w))
            }
            Formula::Everybody(g, f) => {
                let s = self.eval(model, f);
                model.members(g).iter().fold(full, |acc, a| {
                    acc & self.boxed(s, |w| self.succ(a.index(), w))
                })
            }
            Formula::Distributed(g, f) => {
                let s = self.eval(model, f);
                let members = model.members(g);
                self.boxed(s, |w| {
                    members
                        .iter()
                        .fold(full, |acc, a| acc & self.succ(a.index(), w))
                })
            }
            Formula::Common(g, f) => {
                let outside = !self.eval(model, f) & full;
                let members = model.members(g);
                let any_step = |w: usize| {
                    members
                        .iter()
                        .fold(0u64, |acc, a| acc | self.succ(a.index(), w))
                };
                // The worlds that reach `outside` in one or more steps, by iterating the
                // one-step preimage to a fixed point.
                let preimage = |target: u64| {
                    (0..self.num_worlds).fold(0u64, |acc, w| {
                        acc | u64::from(any_step(w) & target != 0) << w
                    })
                };
                let mut reaches = preimage(outside);
                loop {
                    let next = reaches | preimage(reaches);
                    if next == reaches {
                        break;
                    }
                    reaches = next;
                }
                !reaches & full
            }
            Formula::After { .. } | Formula::Announce(..) => {
                let set = model.eval_general(formula);
                set.as_words().first().copied().unwrap_or(0)
            }
        }
    }
}
