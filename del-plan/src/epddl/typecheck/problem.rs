//! Checking of a problem: its domain, objects, agents and groups, facts, initial state
//! (explicit or a finitary S5 theory) and goal.

use rustc_hash::FxHashMap;

use super::checker::{Checker, EntityKind};
use super::formulas::FormulaRole;
use super::types::TypeTable;
use crate::epddl::ast::{
    Domain, ExplicitState, InitialState, Name, Problem, Term, TheoryFormula, TheoryShape,
};
use crate::epddl::diagnostics::DiagnosticKind;

impl<'t> Checker<'t> {
    /// Declares objects, agents and agent groups.
    pub(crate) fn declare_problem_entities(&mut self, problem: &'t Problem) {
        self.set_context(Some("objects declaration".into()));
        for object in &problem.objects {
            let ty = self.entity_type(object.ty.as_ref(), TypeTable::OBJECT, TypeTable::OBJECT);
            self.declare_entity(
                &object.name,
                ty.unwrap_or(TypeTable::OBJECT),
                EntityKind::Object,
            );
        }
        self.set_context(Some("agents declaration".into()));
        for agent in &problem.agents {
            let ty = self.entity_type(agent.ty.as_ref(), TypeTable::AGENT, TypeTable::AGENT);
            self.declare_entity(
                &agent.name,
                ty.unwrap_or(TypeTable::AGENT),
                EntityKind::Agent,
            );
        }
        for group in &problem.agent_groups {
            self.set_context(Some(format!("agent group `{}`", group.name.text)));
            self.require(group.span, ":agent-groups", "agent groups");
            let ty_ref = group.ty.clone().map(crate::epddl::ast::TypeRef::Named);
            let ty = self.entity_type(
                ty_ref.as_ref(),
                TypeTable::AGENT_GROUP,
                TypeTable::AGENT_GROUP,
            );
            self.declare_entity(
                &group.name,
                ty.unwrap_or(TypeTable::AGENT_GROUP),
                EntityKind::AgentGroup,
            );
        }
        // Members are checked once every agent is known.
        for group in &problem.agent_groups {
            self.set_context(Some(format!("agent group `{}`", group.name.text)));
            self.check_list(&group.members, TypeTable::AGENT, &mut |c, terms| {
                for t in terms {
                    c.check_agent(t, false);
                }
            });
        }
    }

    /// Checks everything in the problem after the entities are declared.
    pub(crate) fn check_problem(&mut self, domain: &'t Domain, problem: &'t Problem) {
        let problem_name = problem.name.as_ref();
        self.set_context(Some("problem domain".into()));
        match (&problem.domain, &domain.name) {
            (Some(named), Some(actual)) if named.text != actual.text => self.error(
                DiagnosticKind::DomainMismatch,
                named.span,
                format!(
                    "the problem is for domain `{}`, but it is checked against domain `{}`",
                    named.text, actual.text
                ),
            ),
            (None, _) => {
                if let Some(name) = problem_name {
                    self.error(
                        DiagnosticKind::MissingSection,
                        name.span,
                        "the problem has no `(:domain …)`".into(),
                    );
                }
            }
            _ => {}
        }
        if !self
            .entities
            .values()
            .any(|e| self.types.is_subtype(e.ty, TypeTable::AGENT))
        {
            if let Some(name) = problem_name {
                self.error(
                    DiagnosticKind::NoAgents,
                    name.span,
                    "the task declares no agent (use `(:agents …)` or an agent constant)".into(),
                );
            }
        }
        self.set_context(Some("facts initialisation".into()));
        if let Some(first) = problem.facts.first() {
            self.require(first.span, ":facts", "`:facts-init`");
        }
        for atom in &problem.facts {
            self.check_atom(atom);
            if let Some(p) = self.predicates.get(atom.predicate.text.as_str()) {
                if !p.is_fact {
                    self.error(
                        DiagnosticKind::FactMisuse,
                        atom.predicate.span,
                        format!(
                            "`{}` is not a `:fact` predicate and cannot be initialised in `:facts-init`",
                            atom.predicate.text
                        ),
                    );
                }
            }
        }
        self.set_context(Some("initial state".into()));
        match &problem.init {
            Some(InitialState::Explicit(state)) => self.check_explicit_state(state),
            Some(InitialState::Theory(theory, span)) => {
                self.require(
                    *span,
                    ":finitary-S5-theories",
                    "an initial finitary S5 theory",
                );
                self.check_list(theory, TypeTable::OBJECT, &mut |c, f| {
                    c.check_theory_formula(f)
                });
            }
            None => {
                if let Some(name) = problem_name {
                    self.error(
                        DiagnosticKind::MissingSection,
                        name.span,
                        "the problem has no `(:init …)`".into(),
                    );
                }
            }
        }
        self.set_context(Some("goal".into()));
        match &problem.goal {
            Some(goal) => self.check_formula(goal, FormulaRole::Goal),
            None => {
                if let Some(name) = problem_name {
                    self.error(
                        DiagnosticKind::MissingSection,
                        name.span,
                        "the problem has no `(:goal …)`".into(),
                    );
                }
            }
        }
    }

    fn check_theory_formula(&mut self, formula: &'t TheoryFormula) {
        match &formula.shape {
            TheoryShape::Propositional | TheoryShape::Common => {}
            TheoryShape::CommonKnows(agent)
            | TheoryShape::CommonKnowsWhether(agent)
            | TheoryShape::CommonNotKnowsWhether(agent) => self.check_agent(agent, false),
        }
        self.check_formula(&formula.formula, FormulaRole::Theory);
    }

    fn check_explicit_state(&mut self, state: &'t ExplicitState) {
        let mut worlds: FxHashMap<&str, &Name> = FxHashMap::default();
        for world in &state.worlds {
            if let Some(first) = worlds.get(world.text.as_str()) {
                let span = first.span;
                self.error(
                    DiagnosticKind::DuplicateDeclaration,
                    world.span,
                    format!(
                        "world `{}` is already declared at {}:{}",
                        world.text, span.line, span.col
                    ),
                );
            } else {
                worlds.insert(world.text.as_str(), world);
            }
        }
        let check_world = |c: &mut Self, name: &Name| {
            if !worlds.contains_key(name.text.as_str()) {
                c.error(
                    DiagnosticKind::UndeclaredWorld,
                    name.span,
                    format!("undeclared world `{}`", name.text),
                );
            }
        };
        let mut owners: FxHashMap<&str, &Name> = FxHashMap::default();
        for relation in &state.relations {
            let owner = &relation.owner;
            match self.entities.get(owner.text.as_str()) {
                None => self.error(
                    DiagnosticKind::UndeclaredEntity,
                    owner.span,
                    format!("unknown agent `{}` in relations", owner.text),
                ),
                Some(e) if !self.types.is_subtype(e.ty, TypeTable::AGENT) => {
                    let message = format!(
                        "`{}` is not an agent (its type is `{}`)",
                        owner.text,
                        self.types.name(e.ty)
                    );
                    self.error(DiagnosticKind::NotAnAgent, owner.span, message);
                }
                Some(_) => {
                    if let Some(first) = owners.get(owner.text.as_str()) {
                        let span = first.span;
                        self.warning(
                            DiagnosticKind::SuspiciousRelation,
                            owner.span,
                            format!(
                                "the relation of agent `{}` is already given at {}:{}; both are used",
                                owner.text, span.line, span.col
                            ),
                        );
                    } else {
                        owners.insert(owner.text.as_str(), owner);
                    }
                }
            }
            self.check_list(&relation.pairs, TypeTable::WORLD, &mut |c, pair| {
                for node in [&pair.from, &pair.to] {
                    match node {
                        Term::Entity(name) => check_world(c, name),
                        Term::Variable(_) => {
                            c.check_term_against(node, &[TypeTable::WORLD], "relation end")
                        }
                    }
                }
            });
        }
        let mut agents: Vec<(&str, crate::epddl::Span)> = self
            .entities
            .iter()
            .filter(|(_, e)| self.types.is_subtype(e.ty, TypeTable::AGENT))
            .map(|(n, e)| (*n, e.span))
            .collect();
        agents.sort_by_key(|(_, span)| (span.file, span.start));
        for (agent, _) in agents {
            if !owners.contains_key(agent) {
                self.warning(
                    DiagnosticKind::SuspiciousRelation,
                    state.span,
                    format!(
                        "agent `{agent}` has no relation in the initial state, so it considers no \
                         world possible"
                    ),
                );
            }
        }
        let mut labelled: FxHashMap<&str, &Name> = FxHashMap::default();
        for label in &state.labels {
            check_world(self, &label.world);
            if let Some(first) = labelled.get(label.world.text.as_str()) {
                let span = first.span;
                self.error(
                    DiagnosticKind::DuplicateDeclaration,
                    label.world.span,
                    format!(
                        "the label of world `{}` is already given at {}:{}",
                        label.world.text, span.line, span.col
                    ),
                );
            } else {
                labelled.insert(label.world.text.as_str(), &label.world);
            }
            self.check_list(&label.atoms, TypeTable::OBJECT, &mut |c, atom| {
                c.check_changeable_atom(atom, "a world label")
            });
        }
        for world in &state.designated {
            check_world(self, world);
        }
        if state.designated.len() > 1 {
            self.require(
                state.designated[1].span,
                ":multi-pointed-models",
                "several designated worlds",
            );
        }
    }
}
