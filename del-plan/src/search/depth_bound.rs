//! An admissible lower bound on the depth of a policy from a state, for AO*: the number of
//! layers of actions that must still act, world by world, before the goal can hold, read off
//! which actions can change the truth of which formulas (the invariance lemma of
//! [`commutation`](super::commutation)).
//!
//! # The bound
//!
//! An action b *touches* a formula φ unless φ is invariant under b (no atom φ reads is
//! assigned by b, every knower of φ is blind to b): then φ holds at (w, e) after b iff it held
//! at w. Layers of actions: L1 = the actions that touch the goal G; L(k+1) = L1 ∪ … ∪ Lk and
//! the actions that touch the precondition of a designated event of an action of layer k. An
//! action's *level* λ(b) is the first layer it is in (none: irrelevant). At a world w of a
//! state, P(w) = 0 if G holds at w, otherwise the least level of an action with a designated
//! event whose precondition holds at w, or ∞. The bound at a state is the largest P(w) over
//! its designated worlds, computed as the least k for which every designated world satisfies
//! G or a designated precondition of level at most k ([`DepthBound::at`]).
//!
//! **Theorem.** Every policy from a state s has depth at least max P(w) over the designated
//! worlds w of s (plain truth throughout; strict truth implies it).
//!
//! *Proof.* Follow a designated world w down the policy: each action b applied at a state
//! holding a descendant w' of w keeps one descendant (w', e) with e designated and pre(e) true
//! at w', in the outcome the executor observes, until a leaf, where G holds at the descendant.
//! P drops by at most one per action: let P(w') = p ≥ 2 and b be applied at w' with event e.
//! If b is relevant, λ(b) ≥ p, since pre(e) holds at w'. Every designated precondition of an
//! action c with λ(c) ≤ p − 2 is false at w', and b does not touch it (it would put b in
//! layer λ(c) + 1 ≤ p − 1); nor does b touch G (it would be of level 1). So G and those
//! preconditions are false at (w', e) too (lemma), and P((w', e)) ≥ p − 1. With p = ∞ the same
//! argument shows b irrelevant and P stays ∞. A leaf has P = 0, so the branch has at least
//! P(w) actions. ∎
//!
//! A state with a designated world of bound ∞ has no policy at all (a dead end found before
//! it is expanded). Symmetries of the task map layers to layers, so the bound is the same at a
//! state and at its representative.
//!
//! # Complexity
//!
//! The layers cost one footprint test per (action, formula of the previous layer); the bound
//! at a state one goal test per layer up to the bound (each a disjunction of the layer's
//! preconditions, evaluated on the packed state).

use super::commutation::Footprint;
use del_core::{EventModel, Formula, KripkeModel};

/// The layers of a task's goal and actions, as formulas to test states with.
#[derive(Clone, Debug)]
pub struct DepthBound {
    /// `tests[k]`: the goal or a designated precondition of an action of level at most
    /// k + 1, as one disjunction.
    tests: Vec<Formula>,
}

impl DepthBound {
    /// The layers of `actions` towards `goal`.
    #[must_use]
    pub fn of<'a>(actions: impl IntoIterator<Item = &'a EventModel>, goal: &Formula) -> Self {
        let actions: Vec<&EventModel> = actions.into_iter().collect();
        let Some(vocab) = actions.first().map(|a| a.vocab().clone()) else {
            return Self { tests: Vec::new() };
        };
        let reads = |f: &Formula| Footprint::of_formula(f, vocab.num_atoms(), vocab.num_agents());
        let footprints: Vec<Footprint> = actions.iter().map(|a| Footprint::of(a)).collect();
        let mut placed = vec![false; actions.len()];
        let mut disjuncts: Vec<Formula> = vec![goal.clone()];
        let mut targets: Vec<Footprint> = vec![reads(goal)];
        let mut tests = Vec::new();
        while !targets.is_empty() {
            let mut layer: Vec<Formula> = Vec::new();
            for (b, action) in actions.iter().enumerate() {
                if placed[b] || !targets.iter().any(|t| footprints[b].touches(t)) {
                    continue;
                }
                placed[b] = true;
                for e in action.designated().iter() {
                    let pre = action.event(e).precondition();
                    if !layer.contains(pre) && !disjuncts.contains(pre) {
                        layer.push(pre.clone());
                    }
                }
            }
            disjuncts.extend(layer.iter().cloned());
            tests.push(Formula::or(disjuncts.iter().cloned()));
            targets = layer.iter().map(reads).collect();
        }
        Self { tests }
    }

    /// The bound at a state, given a test of whether a formula holds at every designated
    /// world of it: `u32::MAX` when some designated world can never reach the goal. It is
    /// at least 1 wherever the goal does not hold (the caller tests the goal itself).
    ///
    /// # Errors
    ///
    /// What `holds` returns.
    pub fn at<E>(&self, mut holds: impl FnMut(&Formula) -> Result<bool, E>) -> Result<u32, E> {
        for (k, test) in self.tests.iter().enumerate() {
            if holds(test)? {
                return Ok(u32::try_from(k + 1).unwrap_or(u32::MAX));
            }
        }
        Ok(u32::MAX)
    }

    /// [`at`](Self::at) a model that is not the goal.
    ///
    /// # Errors
    ///
    /// A formula of the task that does not fit the model's vocabulary.
    pub fn at_model(&self, model: &KripkeModel) -> Result<u32, del_core::CheckError> {
        self.at(|test| model.satisfies(test))
    }
}
