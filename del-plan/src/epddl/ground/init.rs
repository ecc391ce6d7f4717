//! Grounding of the initial state: an explicit one world by world, or a finitary S5 theory
//! turned into a Kripke model the way plank does it.
//!
//! For a theory, the worlds are the valuations that satisfy every `[C. All] φ` and
//! `[C. All] [i] φ`; literals that those formulas assert at their top level, and facts, are
//! fixed, and every other atom ranges over both values. The designated worlds are those that
//! also satisfy the propositional formulas. Agent i cannot tell two worlds apart iff they agree
//! on every φ of a `[C. All] [Kw. i] φ`; `[C. All] <Kw. i> φ` adds no constraint.

use std::sync::Arc;

use del_core::{AgentId, AtomId, Formula, KripkeModel, ModelBuilder, Vocabulary, WorldId};
use fixedbitset::FixedBitSet;
use rustc_hash::FxHashMap;

use super::formulas::{GResult, Grounder, LocalNames};
use crate::epddl::ast::{ExplicitState, List, Term, TheoryFormula, TheoryShape};
use crate::epddl::diagnostics::{Diagnostic, DiagnosticKind};
use crate::epddl::source::Span;
use crate::epddl::typecheck::TypeTable;

/// At most this many free atoms are enumerated (2^24 valuations).
pub const MAX_FREE_ATOMS: usize = 24;

/// Evaluates a propositional formula on a valuation; `None` for a modal formula.
pub(crate) fn eval(f: &Formula, valuation: &FixedBitSet) -> Option<bool> {
    Some(match f {
        Formula::True => true,
        Formula::False => false,
        Formula::Atom(a) => valuation.contains(a.index()),
        Formula::Not(g) => !eval(g, valuation)?,
        Formula::And(gs) => {
            for g in gs {
                if !eval(g, valuation)? {
                    return Some(false);
                }
            }
            true
        }
        Formula::Or(gs) => {
            for g in gs {
                if eval(g, valuation)? {
                    return Some(true);
                }
            }
            false
        }
        Formula::Implies(a, b) => !eval(a, valuation)? || eval(b, valuation)?,
        Formula::Iff(a, b) => eval(a, valuation)? == eval(b, valuation)?,
        Formula::OneOf(gs) => {
            let mut count = 0;
            for g in gs {
                count += usize::from(eval(g, valuation)?);
            }
            count == 1
        }
        _ => return None,
    })
}

fn model_error(span: Span, e: impl std::fmt::Display) -> Diagnostic {
    Diagnostic::error(
        DiagnosticKind::ModelConstruction,
        span,
        format!("cannot build the initial state: {e}"),
    )
    .with_context(Some("initial state".into()))
}

impl<'t> Grounder<'_, 't> {
    /// The initial Kripke model of an explicit state.
    pub(crate) fn explicit_state(
        &mut self,
        state: &'t ExplicitState,
        vocab: &Arc<Vocabulary>,
    ) -> GResult<KripkeModel> {
        let mut builder = ModelBuilder::new(vocab.clone());
        let by_name: FxHashMap<&'t str, u32> = state
            .worlds
            .iter()
            .enumerate()
            .map(|(i, w)| (w.text.as_str(), i as u32))
            .collect();
        let mut labels: Vec<FixedBitSet> = vec![self.facts.clone(); state.worlds.len()];
        let saved = self.local.replace(LocalNames {
            ty: TypeTable::WORLD,
            by_name: by_name.clone(),
            count: state.worlds.len() as u32,
        });
        let mut result = Ok(());
        for label in &state.labels {
            let w = by_name[label.world.text.as_str()] as usize;
            result = result.and_then(|()| {
                self.for_each_in_list(&label.atoms, TypeTable::OBJECT, &mut |g, atom| {
                    let a = g.atom(atom);
                    labels[w].insert(a);
                    Ok(())
                })
            });
        }
        for (w, name) in state.worlds.iter().enumerate() {
            let atoms: Vec<AtomId> = labels[w].ones().map(AtomId::new).collect();
            builder.add_named_world(&name.text, atoms);
        }
        for relation in &state.relations {
            let entity = self.universe.by_name[relation.owner.text.as_str()];
            let agent = AgentId::new(self.universe.agent_of_entity[&entity]);
            let mut edges = Vec::new();
            result = result.and_then(|()| {
                self.for_each_in_list(&relation.pairs, TypeTable::WORLD, &mut |g, pair| {
                    edges.push((
                        WorldId::new(g.value(&pair.from) as usize),
                        WorldId::new(g.value(&pair.to) as usize),
                    ));
                    Ok(())
                })
            });
            builder.add_edges(agent, edges);
        }
        self.local = saved;
        result?;
        for w in &state.designated {
            builder.designate(WorldId::new(by_name[w.text.as_str()] as usize));
        }
        builder.build().map_err(|e| model_error(state.span, e))
    }

    /// The initial Kripke model of a finitary S5 theory.
    ///
    /// # Complexity
    ///
    /// O(2^f · |theory|) for f free atoms (at most [`MAX_FREE_ATOMS`]), plus O(W · |Kw formulas|)
    /// for the relations of W worlds.
    pub(crate) fn theory_state(
        &mut self,
        theory: &'t List<TheoryFormula>,
        span: Span,
        vocab: &Arc<Vocabulary>,
    ) -> GResult<KripkeModel> {
        let num_agents = self.universe.agents.len();
        let mut designated_formulas = Vec::new();
        let mut world_formulas = Vec::new();
        let mut kw_formulas: Vec<Vec<Formula>> = vec![Vec::new(); num_agents];
        self.for_each_in_list(theory, TypeTable::OBJECT, &mut |g, tf| {
            let f = g.formula(&tf.formula)?;
            match &tf.shape {
                TheoryShape::Propositional => designated_formulas.push(f),
                TheoryShape::Common | TheoryShape::CommonKnows(_) => world_formulas.push(f),
                TheoryShape::CommonKnowsWhether(agent) => {
                    let a = g.agent_index(agent);
                    kw_formulas[a].push(f);
                }
                TheoryShape::CommonNotKnowsWhether(_) => {}
            }
            Ok(())
        })?;
        let num_atoms = self.universe.atom_list.len();
        let mut base = FixedBitSet::with_capacity(num_atoms);
        let mut fixed = FixedBitSet::with_capacity(num_atoms);
        for f in &world_formulas {
            fix_literals(f, &mut base, &mut fixed);
        }
        for a in 0..num_atoms {
            if self.universe.atom_is_fact[a] {
                fixed.insert(a);
                base.set(a, self.facts.contains(a));
            }
        }
        let free: Vec<usize> = (0..num_atoms).filter(|&a| !fixed.contains(a)).collect();
        if free.len() > MAX_FREE_ATOMS {
            return Err(Diagnostic::error(
                DiagnosticKind::InconsistentInitialState,
                span,
                format!(
                    "the theory leaves {} atoms free ({} valuations); at most {MAX_FREE_ATOMS} \
                     free atoms are enumerated",
                    free.len(),
                    if free.len() < 64 {
                        (1u64 << free.len()).to_string()
                    } else {
                        "too many".into()
                    }
                ),
            )
            .with_context(Some("initial state".into())));
        }
        let all_worlds = Formula::and(world_formulas);
        let all_designated = Formula::and(designated_formulas);
        let not_propositional = || {
            Diagnostic::error(
                DiagnosticKind::InadmissibleTheoryFormula,
                span,
                "a finitary S5 theory formula is not propositional".to_string(),
            )
        };
        let mut worlds: Vec<FixedBitSet> = Vec::new();
        let mut designated = Vec::new();
        // Valuations are enumerated as binary counters over the free atoms, the last free atom
        // varying fastest, as plank does.
        let total: u64 = 1u64 << free.len();
        let mut valuation = base.clone();
        for counter in 0..total {
            for (k, &atom) in free.iter().enumerate() {
                let bit = (counter >> (free.len() - 1 - k)) & 1 == 1;
                valuation.set(atom, bit);
            }
            if eval(&all_worlds, &valuation).ok_or_else(not_propositional)? {
                if eval(&all_designated, &valuation).ok_or_else(not_propositional)? {
                    designated.push(worlds.len());
                }
                worlds.push(valuation.clone());
            }
        }
        if worlds.is_empty() || designated.is_empty() {
            let what = if worlds.is_empty() {
                "world"
            } else {
                "designated world"
            };
            return Err(Diagnostic::error(
                DiagnosticKind::InconsistentInitialState,
                span,
                format!("the initial theory is inconsistent: it allows no {what}"),
            )
            .with_context(Some("initial state".into())));
        }
        let mut builder = ModelBuilder::new(vocab.clone());
        for (i, w) in worlds.iter().enumerate() {
            builder.add_named_world(
                &format!("w{i}"),
                w.ones().map(AtomId::new).collect::<Vec<_>>(),
            );
        }
        for (a, formulas) in kw_formulas.iter().enumerate() {
            // Worlds that agree on every Kw formula of the agent form one class.
            let mut classes: FxHashMap<Vec<bool>, Vec<WorldId>> = FxHashMap::default();
            let mut order = Vec::new();
            for (i, w) in worlds.iter().enumerate() {
                let signature = formulas
                    .iter()
                    .map(|f| eval(f, w).ok_or_else(not_propositional))
                    .collect::<GResult<Vec<bool>>>()?;
                let class = classes.entry(signature.clone()).or_default();
                if class.is_empty() {
                    order.push(signature);
                }
                class.push(WorldId::new(i));
            }
            for signature in order {
                builder.add_class(AgentId::new(a), &classes[&signature]);
            }
        }
        for d in designated {
            builder.designate(WorldId::new(d));
        }
        builder.build().map_err(|e| model_error(span, e))
    }

    fn agent_index(&self, term: &Term) -> usize {
        let e = self.value(term);
        self.universe.agent_of_entity[&e]
    }
}

/// Fixes the atoms of the literals `f` asserts at its top level (through conjunctions).
fn fix_literals(f: &Formula, base: &mut FixedBitSet, fixed: &mut FixedBitSet) {
    match f {
        Formula::Atom(a) => {
            base.insert(a.index());
            fixed.insert(a.index());
        }
        Formula::Not(g) => {
            if let Formula::Atom(a) = &**g {
                base.set(a.index(), false);
                fixed.insert(a.index());
            }
        }
        Formula::And(gs) => gs.iter().for_each(|g| fix_literals(g, base, fixed)),
        _ => {}
    }
}
