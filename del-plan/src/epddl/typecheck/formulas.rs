//! Checking of formulas, atoms, literals and EPDDL lists: declared predicates, arities,
//! argument types, variable scopes, agents of modalities, and the requirements each construct
//! needs.

use super::checker::Checker;
use super::types::{TypeId, TypeTable};
use crate::epddl::ast::{
    Atom, Formula, FormulaKind, List, ListComprehension, Literal, ModalOperator, Modality,
    ModalityIndex,
};
use crate::epddl::diagnostics::DiagnosticKind;

/// Where a formula appears; this decides which requirements its connectives need.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FormulaRole {
    Precondition,
    Postcondition,
    ObsCondition,
    Goal,
    /// The condition of a list comprehension (after `|`): propositional only.
    ListFormula,
    /// The propositional part of a finitary S5 theory formula: no requirements, no modalities.
    Theory,
}

impl FormulaRole {
    /// The suffix of its requirements: `:negative-<suffix>`.
    fn requirement_suffix(self) -> Option<&'static str> {
        Some(match self {
            FormulaRole::Precondition => "preconditions",
            FormulaRole::Postcondition => "postconditions",
            FormulaRole::ObsCondition => "obs-conditions",
            FormulaRole::Goal => "goals",
            FormulaRole::ListFormula => "list-formulas",
            FormulaRole::Theory => return None,
        })
    }
}

/// Whether what the type checker finds in a formula is propositional.
pub(crate) fn is_propositional(formula: &Formula) -> bool {
    match &formula.kind {
        FormulaKind::True
        | FormulaKind::False
        | FormulaKind::Atom(_)
        | FormulaKind::Eq(..)
        | FormulaKind::Neq(..) => true,
        FormulaKind::Not(f) => is_propositional(f),
        FormulaKind::And(fs) | FormulaKind::Or(fs) => fs.iter().all(is_propositional),
        FormulaKind::Imply(a, b) => is_propositional(a) && is_propositional(b),
        FormulaKind::Box(..) | FormulaKind::Diamond(..) => false,
        FormulaKind::Forall(_, f) | FormulaKind::Exists(_, f) => is_propositional(f),
    }
}

impl<'t> Checker<'t> {
    fn require_feature(
        &mut self,
        role: FormulaRole,
        feature: &str,
        at: crate::epddl::Span,
        what: &str,
    ) {
        if let Some(suffix) = role.requirement_suffix() {
            self.require_dynamic(
                at,
                format!(":{feature}-{suffix}"),
                &format!("{what} in {suffix}"),
            );
        }
    }

    /// Checks an atom: declared predicate, arity and argument types.
    pub(crate) fn check_atom(&mut self, atom: &'t Atom) {
        let name = atom.predicate.text.as_str();
        let Some(sig) = self.predicates.get(name) else {
            self.error(
                DiagnosticKind::UndeclaredPredicate,
                atom.predicate.span,
                format!("undeclared predicate `{name}`"),
            );
            for arg in &atom.args {
                self.term_type(arg);
            }
            return;
        };
        let params = sig.params.clone();
        self.check_args(
            &format!("predicate `{name}`"),
            atom.predicate.span,
            &atom.args,
            &params,
        );
    }

    /// Checks a literal of an effect or label: like an atom, but facts cannot be changed.
    pub(crate) fn check_changeable_atom(&mut self, atom: &'t Atom, place: &str) {
        self.check_atom(atom);
        if self
            .predicates
            .get(atom.predicate.text.as_str())
            .is_some_and(|p| p.is_fact)
        {
            self.error(
                DiagnosticKind::FactMisuse,
                atom.predicate.span,
                format!(
                    "`{}` is a fact and cannot appear in {place}",
                    atom.predicate.text
                ),
            );
        }
    }

    pub(crate) fn check_literal(&mut self, literal: &'t Literal, place: &str) {
        self.check_changeable_atom(&literal.atom, place);
    }

    /// Binds the parameters of a list comprehension and checks its condition; the caller
    /// leaves the scope.
    pub(crate) fn enter_comprehension(&mut self, lc: &'t ListComprehension, default: TypeId) {
        self.bind_params(&lc.params, default);
        if let Some(condition) = &lc.condition {
            self.require(condition.span, ":list-comprehensions", "a `|` condition");
            self.check_formula(condition, FormulaRole::ListFormula);
        }
    }

    /// Checks every element of an EPDDL list, binding the variables of its `:forall`s.
    pub(crate) fn check_list<T>(
        &mut self,
        list: &'t List<T>,
        default: TypeId,
        element: &mut dyn FnMut(&mut Self, &'t T),
    ) {
        match list {
            List::Single(x) => element(self, x),
            List::And(lists, span) => {
                self.require(*span, ":lists", "`:and` lists");
                for l in lists {
                    self.check_list(l, default, element);
                }
            }
            List::Forall(lc, l, span) => {
                self.require(*span, ":lists", "`:forall` lists");
                let mark = self.scope_mark();
                self.enter_comprehension(lc, default);
                self.check_list(l, default, element);
                self.leave_scope(mark);
            }
        }
    }

    /// Checks a formula in the given role.
    pub(crate) fn check_formula(&mut self, formula: &'t Formula, role: FormulaRole) {
        let span = formula.span;
        match &formula.kind {
            FormulaKind::True | FormulaKind::False => {}
            FormulaKind::Atom(atom) => {
                self.check_atom(atom);
                let is_fact = self
                    .predicates
                    .get(atom.predicate.text.as_str())
                    .is_none_or(|p| p.is_fact);
                if role == FormulaRole::ListFormula && !is_fact {
                    self.error(
                        DiagnosticKind::NonStaticCondition,
                        atom.predicate.span,
                        format!(
                            "`{}` is not a fact: a list-comprehension condition may only use \
                             facts and equality, which grounding decides",
                            atom.predicate.text
                        ),
                    );
                }
            }
            FormulaKind::Eq(a, b) | FormulaKind::Neq(a, b) => {
                self.require(span, ":equality", "equality");
                for term in [a, b] {
                    self.term_type(term);
                }
            }
            FormulaKind::Not(f) => {
                self.require_feature(role, "negative", span, "`not`");
                self.check_formula(f, role);
            }
            FormulaKind::And(fs) => fs.iter().for_each(|f| self.check_formula(f, role)),
            FormulaKind::Or(fs) => {
                self.require_feature(role, "disjunctive", span, "`or`");
                fs.iter().for_each(|f| self.check_formula(f, role));
            }
            FormulaKind::Imply(a, b) => {
                self.require_feature(role, "negative", span, "`imply`");
                self.check_formula(a, role);
                self.check_formula(b, role);
            }
            FormulaKind::Box(m, f) | FormulaKind::Diamond(m, f) => {
                match role {
                    FormulaRole::ListFormula => self.error(
                        DiagnosticKind::ModalityNotAllowed,
                        m.span,
                        "a list-comprehension condition must be propositional".into(),
                    ),
                    FormulaRole::Theory => self.error(
                        DiagnosticKind::InadmissibleTheoryFormula,
                        m.span,
                        "a finitary S5 theory formula must be φ, [C. All] φ, [C. All] [i] φ, \
                         [C. All] [Kw. i] φ or [C. All] <Kw. i> φ with φ propositional"
                            .into(),
                    ),
                    _ => self.require_feature(role, "modal", m.span, "modalities"),
                }
                self.check_modality(m);
                self.check_formula(f, role);
            }
            FormulaKind::Forall(lc, f) | FormulaKind::Exists(lc, f) => {
                let feature = if matches!(formula.kind, FormulaKind::Forall(..)) {
                    "universal"
                } else {
                    "existential"
                };
                self.require_feature(role, feature, span, "quantifiers");
                let mark = self.scope_mark();
                self.enter_comprehension(lc, TypeTable::OBJECT);
                self.check_formula(f, role);
                self.leave_scope(mark);
            }
        }
    }

    fn check_modality(&mut self, m: &'t Modality) {
        match m.operator {
            ModalOperator::Knows => {}
            ModalOperator::KnowsWhether => {
                self.require(m.span, ":knowing-whether", "`Kw.`");
            }
            ModalOperator::Common => self.require(m.span, ":common-knowledge", "`C.`"),
            ModalOperator::Distributed => self.require(
                m.span,
                ":distributed-knowledge",
                "`D.` (a delkit extension)",
            ),
        }
        match &m.index {
            ModalityIndex::Term(t) => self.check_agent(t, true),
            ModalityIndex::All(span) => self.require(*span, ":group-modalities", "`All`"),
            ModalityIndex::Group(list, span) => {
                self.require(*span, ":group-modalities", "groups of agents");
                self.check_list(list, TypeTable::AGENT, &mut |c, terms| {
                    for t in terms {
                        c.check_agent(t, false);
                    }
                });
            }
        }
    }
}
